// Standard torque from the tangential force (thesis Eq. 4.1): m_t = R x f_t,
// R from each body's centre to the contact point.
#include "contact/registry.hpp"

namespace millsim {
namespace {

class StandardTorque final : public TorqueModel {
 public:
  void apply(const ContactKinematics& k, ContactForces& f) const override {
    f.ma_t = k.ra.cross(f.ft);
    f.mb_t = -k.rb.cross(f.ft);
  }
};

const bool registered = register_model<TorqueModel>(
    "standard", [](const ParamFn&) { return std::make_unique<StandardTorque>(); });

}  // namespace
}  // namespace millsim
