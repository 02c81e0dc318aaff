// Linear spring-dashpot normal force (thesis Table 2-4, Table 4-5):
//   f_n = kn delta - c_n v_n,   c_n = 2 zeta_n sqrt(m_eff kn).
// c_n is corrected for the explicit step unless contact.exact_damping = 0 (dashpot.hpp).
// No clamp by default: the analytic restitution exp(-pi zeta/sqrt(1-zeta^2)) and
// LIGGGHTS' hooke model both let the dashpot pull briefly at the end of a contact.
#include <cmath>

#include "contact/dashpot.hpp"
#include "contact/registry.hpp"

namespace millsim {
namespace {

class LinearNormal final : public NormalModel {
 public:
  LinearNormal(bool no_tension, bool exact) : no_tension_(no_tension), exact_(exact) {}
  void apply(const PairParams& p, const ContactKinematics& k, ContactForces& f) const override {
    const double cn = dashpot(p.zeta_n, k.m_eff, p.kn, k.dt, exact_);
    f.fn = p.kn * k.delta - cn * k.vn;
    if (no_tension_ && f.fn < 0) f.fn = 0;
    f.e_n = 0.5 * p.kn * k.delta * k.delta;
    f.p_n = -p.kn * k.delta * k.vn;
    // What the force takes beyond the spring: c_n v_n^2, or the spring's own pull
    // when no_tension clamps the force (then v_n > 0, so it is still a loss).
    f.d_n = -(f.fn - p.kn * k.delta) * k.vn;
  }

 private:
  bool no_tension_, exact_;
};

const bool registered = register_model<NormalModel>("linear", [](const ParamFn& param) {
  return std::make_unique<LinearNormal>(param("no_tension", 0.0) != 0.0, param("exact_damping", 1.0) != 0.0);
});

}  // namespace
}  // namespace millsim
