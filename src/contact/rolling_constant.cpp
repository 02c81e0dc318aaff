// Constant directional torque (thesis Table 2-4, method 2):
//   m_r = -min(mu_r R_eff |f_n|, mu_r R_eff |f_n| |w_t| / omega0) w_t/|w_t|
// with w_t the tangential part of omega_a - omega_b (twisting excluded).
// The viscous branch below omega0 is Table 2-4's second argument of the min: it
// stops the torque flipping sign every step once the relative rolling stops.
#include <algorithm>
#include <cmath>

#include "contact/registry.hpp"
#include "core/error.hpp"

namespace millsim {
namespace {

class ConstantRolling final : public RollingModel {
 public:
  explicit ConstantRolling(double omega0) : omega0_(omega0) {}
  void apply(const PairParams& p, const ContactKinematics& k, ContactHistory&,
             ContactForces& f) const override {
    const Vec3 wt = k.w_rel - k.w_rel.dot(k.n) * k.n;
    const double w = wt.norm();
    if (w == 0) return;
    const double mmax = p.mu_r * k.r_eff * std::abs(f.fn);
    f.m_roll = -mmax / std::max(w, omega0_) * wt;
    f.d_r = -f.m_roll.dot(wt);
  }

 private:
  double omega0_;
};

const bool registered = register_model<RollingModel>("constant", [](const ParamFn& param) {
  const double omega0 = param("rolling_omega0", 0.01);
  if (!(omega0 > 0)) throw InputError("contact.rolling_omega0: must be > 0 rad/s");
  return std::make_unique<ConstantRolling>(omega0);
});

const bool keys = register_pair_keys<RollingModel>("constant", {"rolling_friction"});

}  // namespace
}  // namespace millsim
