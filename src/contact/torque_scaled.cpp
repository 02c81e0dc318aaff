// Reduced torque (thesis section 4.2.8): m_t = alpha (R x f_t), forces unchanged.
// The thesis found the charge over-rotates under Eq. 4.1; alpha < 1 weakens the
// spin-up without touching the force model. The moments no longer pair with the
// force's work: the ledger books the difference as the torque model's own line.
// The mill is not a spinning particle: its moment about the axis is the force's
// own (r_b x f_t, full lever). Scaling it too, as this model did before the
// ledger caught it, let the liner drag the charge while the motor felt alpha of
// the reaction: at alpha = 0.5 on lab-3d the motor's work came out 37 % low.
#include "contact/registry.hpp"
#include "core/error.hpp"

namespace millsim {
namespace {

class ScaledTorque final : public TorqueModel {
 public:
  explicit ScaledTorque(double alpha) : alpha_(alpha) {}
  void apply(const ContactKinematics& k, ContactForces& f) const override {
    f.ma_t = alpha_ * k.ra.cross(f.ft);
    f.mb_t = k.wall ? Vec3(-k.rb.cross(f.ft)) : Vec3(-alpha_ * k.rb.cross(f.ft));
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
