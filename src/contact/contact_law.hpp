#pragma once
// A contact law is the composition of four named sub-models, applied in a fixed
// order (the tangential cap and the rolling cap read the normal force).
#include <memory>
#include <string>
#include <vector>

#include "contact/fused_law.hpp"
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
  // fused = false keeps the sub-models' contact-by-contact path even where a fused
  // kernel is registered (the check that both give the same bits).
  ContactLaw(const ContactLawNames& names, const ParamFn& param, bool fused = true);

  void evaluate(const PairParams& p, const ContactKinematics& k, ContactHistory& h,
                ContactForces& f) const {
    normal_->apply(p, k, f);
    tangential_->apply(p, k, h, f);
    torque_->apply(k, f);
    rolling_->apply(p, k, h, f);
  }
  // n <= kBatch contacts at once: the selected models' fused kernel where one is
  // registered (contact/fused_*.cpp), else evaluate() contact by contact. Same bits.
  // Every field of f[i] is set (f may hold the last batch's values).
  static constexpr int kBatch = FusedLaw::kBatch;
  void evaluate_batch(int n, const PairParams* const* p, const ContactKinematics* k, ContactHistory* h,
                      ContactForces* f) const {
    if (fused_) return fused_->apply(n, p, k, h, f);
    for (int i = 0; i < n; ++i) {
      f[i] = ContactForces{};
      evaluate(*p[i], k[i], h[i], f[i]);
    }
  }
  bool is_fused() const { return fused_ != nullptr; }
  const FusedLaw* fused() const { return fused_.get(); }  // null: contact by contact
  const ContactLawNames& names() const { return names_; }

 private:
  ContactLawNames names_;
  std::unique_ptr<NormalModel> normal_;
  std::unique_ptr<TangentialModel> tangential_;
  std::unique_ptr<TorqueModel> torque_;
  std::unique_ptr<RollingModel> rolling_;
  std::unique_ptr<FusedLaw> fused_;  // null: no kernel for this composition, or not wanted
};

}  // namespace millsim
