// Elastic-plastic spring-dashpot rolling resistance (thesis Table 2-4, method 1;
// Ai et al. 2011 type C):
//   m_k <- m_k rotated into the tangent plane - k_r w_t dt,  |m_k| <= mu_r R_eff |f_n|
//   m_r = m_k - C_r w_t while below the cap; m_r = m_k at the cap (full mobilisation)
//   k_r = 2.25 kn mu_r^2 R_eff^2 unless given,  C_r = 2 zeta_r sqrt(I_eff k_r).
#include <cmath>

#include "contact/registry.hpp"

namespace millsim {
namespace {

class EpsdRolling final : public RollingModel {
 public:
  void apply(const PairParams& p, const ContactKinematics& k, ContactHistory& h,
             ContactForces& f) const override {
    const double kr = p.k_r > 0 ? p.k_r : 2.25 * p.kn * p.mu_r * p.mu_r * k.r_eff * k.r_eff;
    if (kr <= 0) return;
    const Vec3 wt = k.w_rel - k.w_rel.dot(k.n) * k.n;
    const Vec3 mk_rot = into_tangent_plane(h.mr, k.n);
    const Vec3 mk_trial = mk_rot - kr * k.dt * wt;
    Vec3 mk = mk_trial;
    const double mmax = p.mu_r * k.r_eff * std::abs(f.fn);
    const double mag = mk.norm();
    if (mag > mmax) {
      // Radial return: the spring shrinks along itself, the rest is rolling slip.
      mk = mag > 0 ? Vec3(mk * (mmax / mag)) : Vec3::Zero();
      f.m_roll = mk;
      f.d_r = mk.dot(mk_trial - mk) / (kr * k.dt);
    } else {
      const double cr = 2.0 * p.zeta_r * std::sqrt(k.i_eff * kr);
      f.m_roll = mk - cr * wt;
      f.d_r = cr * wt.squaredNorm();
    }
    f.p_r = mk.dot(mk - mk_rot) / (kr * k.dt);
    f.lost_r = 0.5 * (h.mr.squaredNorm() - mk_rot.squaredNorm()) / kr;
    h.mr = mk;
    f.e_r = 0.5 * mk.squaredNorm() / kr;
  }
};

const bool registered = register_model<RollingModel>(
    "epsd", [](const ParamFn&) { return std::make_unique<EpsdRolling>(); });

const bool keys = register_pair_keys<RollingModel>("epsd", {"rolling_friction", "rolling_stiffness", "rolling_damping"});

}  // namespace
}  // namespace millsim
