#pragma once
// A fused law: one composition of four named sub-models written out as a single kernel
// over a batch of contacts, registered under "normal/tangential/torque/rolling"
// (fused_key). Lane by lane it performs the sub-models' own floating-point operations
// in their order, so it gives their bits (tests/test_fused_law.cpp holds it to that);
// what it gains is that the batch's contacts go through the chain of roots and
// divisions side by side, with selects instead of the stick/slip branch, and the
// compiler sees the four models together. A law without one runs its sub-models
// contact by contact; a new sub-model needs no fused kernel.
#include <string>

#include "contact/submodels.hpp"

namespace millsim {

struct FusedLaw {
  static constexpr int kBatch = 8;  // contacts per call at most
  virtual ~FusedLaw() = default;
  // n <= kBatch contacts: p[i], k[i] in; h[i] updated; every field of f[i] set.
  virtual void apply(int n, const PairParams* const* p, const ContactKinematics* k, ContactHistory* h,
                     ContactForces* f) const = 0;
  // Whether it reads k.r_eff and k.i_eff (four divisions a body pair): the force stage
  // leaves them unset for a kernel that does not.
  virtual bool reads_rolling_terms() const = 0;
};

inline std::string fused_key(const std::string& normal, const std::string& tangential, const std::string& torque,
                             const std::string& rolling) {
  return normal + "/" + tangential + "/" + torque + "/" + rolling;
}

}  // namespace millsim
