#include "contact/contact_law.hpp"

#include <algorithm>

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

struct Reader {
  std::string kind, name;
  std::vector<std::string> keys;
};

template <class Base>
void record(const std::string& kind, std::vector<Reader>& out) {
  for (const auto& n : model_names<Base>()) {
    Reader r{kind, n, {}};
    make_model<Base>(n, [&r](const std::string& key, double fallback) {
      r.keys.push_back(key);
      return fallback;
    });
    out.push_back(std::move(r));
  }
}

const std::vector<Reader>& readers() {
  static const std::vector<Reader> all = [] {
    std::vector<Reader> v;
    record<NormalModel>("normal", v);
    record<TangentialModel>("tangential", v);
    record<TorqueModel>("torque", v);
    record<RollingModel>("rolling", v);
    return v;
  }();
  return all;
}

bool selected(const Reader& r, const ContactLawNames& n) {
  return (r.kind == "normal" && r.name == n.normal) || (r.kind == "tangential" && r.name == n.tangential) ||
         (r.kind == "torque" && r.name == n.torque) || (r.kind == "rolling" && r.name == n.rolling);
}

}  // namespace

std::vector<std::string> contact_key_readers(const std::string& key) {
  std::vector<std::string> out;
  for (const Reader& r : readers())
    if (std::find(r.keys.begin(), r.keys.end(), key) != r.keys.end()) out.push_back(r.kind + " model '" + r.name + "'");
  return out;
}

std::vector<std::string> contact_param_keys() {
  std::vector<std::string> out;
  for (const Reader& r : readers())
    for (const auto& k : r.keys)
      if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  return out;
}

std::vector<std::string> contact_param_keys(const ContactLawNames& names) {
  std::vector<std::string> out;
  for (const Reader& r : readers())
    if (selected(r, names))
      for (const auto& k : r.keys)
        if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  return out;
}

ContactLaw::ContactLaw(const ContactLawNames& names, const ParamFn& param, bool fused)
    : names_(names),
      normal_(make_or_throw<NormalModel>("normal", names.normal, param)),
      tangential_(make_or_throw<TangentialModel>("tangential", names.tangential, param)),
      torque_(make_or_throw<TorqueModel>("torque", names.torque, param)),
      rolling_(make_or_throw<RollingModel>("rolling", names.rolling, param)) {
  if (fused) fused_ = make_model<FusedLaw>(fused_key(names.normal, names.tangential, names.torque, names.rolling), param);
}

}  // namespace millsim
