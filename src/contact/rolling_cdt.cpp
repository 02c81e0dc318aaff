// LIGGGHTS 3.x's constant directional torque (rolling_model_cdt.h), for running
// the same law as LIGGGHTS side by side (docs/validation.md):
//   m_r = -mu_r kn delta R_eff (w - (w.n) n) / |w|
// with the elastic normal force kn delta only (no dashpot part), the direction
// normalised before the twist about n is removed (a twisting pair gets less
// torque), w = omega_a - omega_b for a pair but omega_a alone against a wall
// (the liner's own rotation is not subtracted: a ball carried round with the
// shell is braked as if it rolled), R_eff = R_a - delta/2 against a wall, and no
// low-speed branch. millsim books the moment's reaction on the mill (LIGGGHTS'
// mesh stress does not). "constant" is the thesis's model and stays the default.
#include <cmath>

#include "contact/registry.hpp"

namespace millsim {
namespace {

class CdtRolling final : public RollingModel {
 public:
  void apply(const PairParams& p, const ContactKinematics& k, ContactHistory&,
             ContactForces& f) const override {
    const Vec3 w = k.wall ? Vec3(k.w_rel + k.w_b) : k.w_rel;
    const double wn = w.norm();
    if (wn == 0) return;
    const double r_eff = k.wall ? k.r_eff - 0.5 * k.delta : k.r_eff;
    const double mmax = p.mu_r * p.kn * std::max(k.delta, 0.0) * r_eff;
    f.m_roll = -mmax / wn * (w - w.dot(k.n) * k.n);
    // Against a wall the torque follows omega_a, not the relative rotation, so
    // this book (moment against the relative rotation) can come out negative:
    // the law then drives the ball with the liner's spin (docs/equations.md).
    f.d_r = -f.m_roll.dot(k.w_rel);
  }
};

const bool registered =
    register_model<RollingModel>("cdt", [](const ParamFn&) { return std::make_unique<CdtRolling>(); });

const bool keys = register_pair_keys<RollingModel>("cdt", {"rolling_friction"});

}  // namespace
}  // namespace millsim
