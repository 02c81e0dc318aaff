// The tangential law of LIGGGHTS 3.x (tangential_model_history.h), for
// side-by-side runs with the same law: the Coulomb test is on the spring alone,
// and the dashpot acts only while the contact sticks, uncapped.
//   xi <- xi + v_t dt, projected on the current tangent plane
//   kt |xi| >  mu |f_n|  ->  f_t = -mu |f_n| xi/|xi|,  xi = -f_t/kt   (sliding, no dashpot)
//   kt |xi| <= mu |f_n|  ->  f_t = -kt xi - c_t v_t                   (sticking)
// At the first step of an impact xi is near 0, so f_t = -c_t v_t whatever f_n
// is: the dashpot can exceed Coulomb's bound, which spins bodies up faster than
// "history" (docs/validation.md, LIGGGHTS side by side). Not Coulomb's law as
// written; "history" stays the default.
#include <cmath>

#include "contact/dashpot.hpp"
#include "contact/registry.hpp"

namespace millsim {
namespace {

class SpringCapTangential final : public TangentialModel {
 public:
  explicit SpringCapTangential(bool exact) : exact_(exact) {}
  void apply(const PairParams& p, const ContactKinematics& k, ContactHistory& h,
             ContactForces& f) const override {
    // Projected, so a turning contact shortens the spring, as LIGGGHTS does; the
    // energy the projection drops is booked as lost (v_t already lies in the plane).
    const Vec3 xi_rot = h.xi - h.xi.dot(k.n) * k.n;
    const Vec3 xi_trial = xi_rot + k.vt * k.dt;
    Vec3 xi = xi_trial;
    const double cap = p.mu * std::abs(f.fn);
    Vec3 ft = -p.kt * xi;
    const double spring = ft.norm();
    f.sliding = spring > cap;
    if (f.sliding) {
      ft *= cap / spring;
      xi = -ft / p.kt;
      f.d_t = p.kt * xi.dot(xi_trial - xi) / k.dt;  // the slip; xi shrinks along itself, so >= 0
    } else {
      const double ct = dashpot(p.zeta_t, k.m_eff, p.kt, k.dt, exact_);
      ft -= ct * k.vt;
      f.d_t = ct * k.vt.squaredNorm();
    }
    f.p_t = p.kt * xi.dot(xi - xi_rot) / k.dt;
    f.lost_t = 0.5 * p.kt * (h.xi.squaredNorm() - xi_rot.squaredNorm());
    h.xi = xi;
    f.ft = ft;
    f.e_t = 0.5 * p.kt * xi.squaredNorm();
  }

 private:
  bool exact_;
};

const bool registered = register_model<TangentialModel>("spring_cap", [](const ParamFn& param) {
  return std::make_unique<SpringCapTangential>(param("exact_damping", 1.0) != 0.0);
});

}  // namespace
}  // namespace millsim
