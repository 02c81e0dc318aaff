#pragma once
// A contact law is the composition of four named sub-models, applied in a fixed
// order (the tangential cap and the rolling cap read the normal force).
#include <memory>
#include <string>
#include <vector>

#include "contact/submodels.hpp"

namespace millsim {

struct ContactLawNames {
  std::string normal = "linear";
  std::string tangential = "history";
  std::string torque = "standard";
  std::string rolling = "none";
};

// Which registered models read a contact.<key> parameter: "torque model 'scaled'",
// ... (empty when none does). Found by building each model once with a recording
// reader, so a model's keys are whatever its factory reads, declared nowhere else.
std::vector<std::string> contact_key_readers(const std::string& key);
// Every contact.<key> some registered model reads.
std::vector<std::string> contact_param_keys();
// The selected models' keys among them.
std::vector<std::string> contact_param_keys(const ContactLawNames& names);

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
