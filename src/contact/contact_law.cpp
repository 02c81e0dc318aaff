#include "contact/contact_law.hpp"

#include "contact/registry.hpp"
#include "core/error.hpp"

namespace millsim {
namespace {

template <class Base>
std::unique_ptr<Base> make_or_throw(const std::string& kind, const std::string& name,
                                    const ParamFn& param) {
  auto m = make_model<Base>(name, param);
  if (!m) {
    std::string known;
    for (const auto& n : model_names<Base>()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("contact." + kind + ": unknown model '" + name + "' (known: " + known + ")");
  }
  return m;
}

}  // namespace

ContactLaw::ContactLaw(const ContactLawNames& names, const ParamFn& param)
    : names_(names),
      normal_(make_or_throw<NormalModel>("normal", names.normal, param)),
      tangential_(make_or_throw<TangentialModel>("tangential", names.tangential, param)),
      torque_(make_or_throw<TorqueModel>("torque", names.torque, param)),
      rolling_(make_or_throw<RollingModel>("rolling", names.rolling, param)) {}

}  // namespace millsim
