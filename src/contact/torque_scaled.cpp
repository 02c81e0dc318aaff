// Reduced torque (thesis section 4.2.8): m_t = alpha (R x f_t), forces unchanged.
// The thesis found the charge over-rotates under Eq. 4.1; alpha < 1 weakens the
// spin-up without touching the force model. The moments no longer pair with the
// force's work, which is why dissipation is booked from the work actually done.
#include "contact/registry.hpp"
#include "core/error.hpp"

namespace millsim {
namespace {

class ScaledTorque final : public TorqueModel {
 public:
  explicit ScaledTorque(double alpha) : alpha_(alpha) {}
  void apply(const ContactKinematics& k, ContactForces& f) const override {
    f.ma_t = alpha_ * k.ra.cross(f.ft);
    f.mb_t = -alpha_ * k.rb.cross(f.ft);
  }

 private:
  double alpha_;
};

const bool registered = register_model<TorqueModel>("scaled", [](const ParamFn& param) {
  const double alpha = param("alpha", 1.0);
  if (!(alpha >= 0 && alpha <= 1)) throw InputError("contact.alpha: must be in [0, 1]");
  return std::make_unique<ScaledTorque>(alpha);
});

}  // namespace
}  // namespace millsim
