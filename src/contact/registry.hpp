#pragma once
// Name -> factory tables for contact sub-models. A model file adds itself with
//   static const bool reg = register_model<TorqueModel>("scaled", factory);
// so a new law touches one file; the library is an OBJECT library so no
// registration is dropped by the linker.
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/submodels.hpp"

namespace millsim {

template <class Base>
using Factory = std::function<std::unique_ptr<Base>(const ParamFn&)>;

template <class Base>
std::map<std::string, Factory<Base>>& model_table() {
  static std::map<std::string, Factory<Base>> table;
  return table;
}

template <class Base>
bool register_model(const std::string& name, Factory<Base> f) {
  model_table<Base>()[name] = std::move(f);
  return true;
}

template <class Base>
std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const auto& [k, v] : model_table<Base>()) names.push_back(k);
  return names;
}

// The interaction (pair) keys a model reads, e.g. rolling_friction: declared next to
// its registration, so that a scene giving one to a model that ignores it is refused.
template <class Base>
std::map<std::string, std::vector<std::string>>& pair_key_table() {
  static std::map<std::string, std::vector<std::string>> table;
  return table;
}

template <class Base>
bool register_pair_keys(const std::string& name, std::vector<std::string> keys) {
  pair_key_table<Base>()[name] = std::move(keys);
  return true;
}

template <class Base>
std::vector<std::string> pair_keys(const std::string& name) {
  auto& t = pair_key_table<Base>();
  auto it = t.find(name);
  return it == t.end() ? std::vector<std::string>{} : it->second;
}

// Returns nullptr when the name is unknown; the caller reports it with the scene key.
template <class Base>
std::unique_ptr<Base> make_model(const std::string& name, const ParamFn& param) {
  auto& t = model_table<Base>();
  auto it = t.find(name);
  return it == t.end() ? nullptr : it->second(param);
}

}  // namespace millsim
