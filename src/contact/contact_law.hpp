#pragma once
// A contact law is the composition of four named sub-models, applied in a fixed
// order (the tangential cap and the rolling cap read the normal force).
#include <memory>
#include <string>

#include "contact/submodels.hpp"

namespace millsim {

struct ContactLawNames {
  std::string normal = "linear";
  std::string tangential = "history";
  std::string torque = "standard";
  std::string rolling = "none";
};

class ContactLaw {
 public:
  // Throws InputError naming the "contact.<kind>" key for an unknown model.
  ContactLaw(const ContactLawNames& names, const ParamFn& param);

  void evaluate(const PairParams& p, const ContactKinematics& k, ContactHistory& h,
                ContactForces& f) const {
    normal_->apply(p, k, f);
    tangential_->apply(p, k, h, f);
    torque_->apply(k, f);
    rolling_->apply(p, k, h, f);
  }
  const ContactLawNames& names() const { return names_; }

 private:
  ContactLawNames names_;
  std::unique_ptr<NormalModel> normal_;
  std::unique_ptr<TangentialModel> tangential_;
  std::unique_ptr<TorqueModel> torque_;
  std::unique_ptr<RollingModel> rolling_;
};

}  // namespace millsim
