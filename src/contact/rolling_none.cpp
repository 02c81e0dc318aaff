// No rolling resistance: spheres roll freely once the tangential force lets them.
#include "contact/registry.hpp"

namespace millsim {
namespace {

class NoRolling final : public RollingModel {
 public:
  void apply(const PairParams&, const ContactKinematics&, ContactHistory&, ContactForces&) const override {}
};

const bool registered = register_model<RollingModel>(
    "none", [](const ParamFn&) { return std::make_unique<NoRolling>(); });

}  // namespace
}  // namespace millsim
