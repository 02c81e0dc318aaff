// Incremental tangential spring with history plus dashpot, Coulomb-capped:
//   xi <- xi rotated into the current tangent plane (length kept) + v_t dt
//   f_t = -kt xi - c_t v_t,  c_t = 2 zeta_t sqrt(m_eff kt)
//   |f_t| > mu |f_n|  ->  f_t = mu |f_n| f_t/|f_t|,  xi = -f_t/kt   (sliding)
// Truncating xi on sliding keeps the stored spring at the cap, so the force
// stays at mu|f_n| while the slip goes on and relaxes at once when it reverses.
// Energy: the spring takes kt xi_new . (xi_new - xi_rot)/dt; sticking, the dashpot
// dissipates c_t |v_t|^2; sliding, the slip (xi_trial - xi_new) dissipates
// kt xi_new . (xi_trial - xi_new)/dt. The two add up to -f_t . v_t exactly.
#include <cmath>

#include "contact/dashpot.hpp"
#include "contact/registry.hpp"

namespace millsim {
namespace {

class HistoryTangential final : public TangentialModel {
 public:
  explicit HistoryTangential(bool exact) : exact_(exact) {}
  void apply(const PairParams& p, const ContactKinematics& k, ContactHistory& h,
             ContactForces& f) const override {
    const Vec3 xi_rot = into_tangent_plane(h.xi, k.n);
    const Vec3 xi_trial = xi_rot + k.vt * k.dt;
    Vec3 xi = xi_trial;
    const double ct = dashpot(p.zeta_t, k.m_eff, p.kt, k.dt, exact_);
    Vec3 ft = -p.kt * xi - ct * k.vt;
    const double cap = p.mu * std::abs(f.fn);
    const double mag2 = ft.squaredNorm();
    const bool surely_sticks = surely_within(mag2, cap);
    const double mag = surely_sticks ? 0.0 : std::sqrt(mag2);
    f.sliding = !surely_sticks && mag > cap;
    if (f.sliding) {
      ft = mag > 0 ? Vec3(ft * (cap / mag)) : Vec3::Zero();
      xi = p.kt > 0 ? Vec3(-ft / p.kt) : Vec3::Zero();
      f.d_t = p.kt * xi.dot(xi_trial - xi) / k.dt;
    } else {
      f.d_t = ct * k.vt.squaredNorm();
    }
    f.p_t = p.kt * xi.dot(xi - xi_rot) / k.dt;
    f.lost_t = 0.5 * p.kt * (h.xi.squaredNorm() - xi_rot.squaredNorm());  // only when the plane turns through 90 deg
    h.xi = xi;
    f.ft = ft;
    f.e_t = 0.5 * p.kt * xi.squaredNorm();
  }

 private:
  bool exact_;
};

const bool registered = register_model<TangentialModel>(
    "history", [](const ParamFn& param) { return std::make_unique<HistoryTangential>(param("exact_damping", 1.0) != 0.0); });

}  // namespace
}  // namespace millsim
