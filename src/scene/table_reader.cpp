#include "scene/table_reader.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace millsim {

void SceneContext::fail(const std::string& key, const std::string& what) const {
  const std::string where = overridden.count(key) ? "--set " + key : source + ": " + key;
  throw InputError(where + ": " + what);
}

namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::optional<double> as_number(const toml::node* n) {
  if (!n) return std::nullopt;
  if (auto d = n->value_exact<double>()) return *d;
  if (auto i = n->value_exact<std::int64_t>()) return static_cast<double>(*i);
  return std::nullopt;
}

}  // namespace

bool TableReader::has(const std::string& key) const { return t_->contains(key); }

double TableReader::number(const std::string& key, std::optional<double> fallback) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  if (!n) {
    if (!fallback) fail(key, "missing (a number is required)");
    t_->insert_or_assign(key, *fallback);
    return *fallback;
  }
  auto v = as_number(n);
  if (!v) fail(key, "must be a number");
  if (!std::isfinite(*v)) fail(key, "must be finite");
  return *v;
}

double TableReader::positive(const std::string& key, std::optional<double> fallback) const {
  const double v = number(key, fallback);
  if (!(v > 0)) fail(key, "must be > 0 (got " + fmt(v) + ")");
  return v;
}

double TableReader::in_range(const std::string& key, double lo, double hi, std::optional<double> fallback) const {
  const double v = number(key, fallback);
  if (!(v >= lo && v <= hi)) fail(key, "must be in [" + fmt(lo) + ", " + fmt(hi) + "] (got " + fmt(v) + ")");
  return v;
}

std::int64_t TableReader::integer(const std::string& key, std::optional<std::int64_t> fallback) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  if (!n) {
    if (!fallback) fail(key, "missing (an integer is required)");
    t_->insert_or_assign(key, *fallback);
    return *fallback;
  }
  auto v = n->value_exact<std::int64_t>();
  if (!v) fail(key, "must be an integer");
  return *v;
}

std::string TableReader::string(const std::string& key, std::optional<std::string> fallback) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  if (!n) {
    if (!fallback) fail(key, "missing (a string is required)");
    t_->insert_or_assign(key, *fallback);
    return *fallback;
  }
  auto v = n->value_exact<std::string>();
  if (!v) fail(key, "must be a string");
  return *v;
}

Vec3 TableReader::vec3(const std::string& key, std::optional<Vec3> fallback) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  if (!n) {
    if (!fallback) fail(key, "missing (an array of 3 numbers is required)");
    t_->insert_or_assign(key, toml::array{fallback->x(), fallback->y(), fallback->z()});
    return *fallback;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail(key, "must be an array of 3 numbers");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    auto x = as_number(a->get(k));
    if (!x || !std::isfinite(*x)) fail(key, "must be an array of 3 finite numbers");
    v[k] = *x;
  }
  return v;
}

Mat3 TableReader::mat3(const std::string& key) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a || a->size() != 3) fail(key, "must be a 3x3 array [[..],[..],[..]]");
  Mat3 m;
  for (int r = 0; r < 3; ++r) {
    const toml::array* row = a->get(r) ? a->get(r)->as_array() : nullptr;
    if (!row || row->size() != 3) fail(key, "must be a 3x3 array [[..],[..],[..]]");
    for (int c = 0; c < 3; ++c) {
      auto x = as_number(row->get(c));
      if (!x || !std::isfinite(*x)) fail(key, "must hold finite numbers");
      m(r, c) = *x;
    }
  }
  return m;
}

std::vector<std::string> TableReader::strings(const std::string& key) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a) fail(key, "must be an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    auto s = e.value_exact<std::string>();
    if (!s) fail(key, "must be an array of strings");
    out.push_back(*s);
  }
  return out;
}

TableReader TableReader::table(const std::string& key) const {
  ctx_->used.insert(path(key));
  toml::node* n = t_->get(key);
  if (!n) {
    t_->insert_or_assign(key, toml::table{});
    n = t_->get(key);
  }
  toml::table* t = n->as_table();
  if (!t) fail(key, "must be a table");
  return TableReader(t, path(key) + ".", ctx_);
}

std::vector<TableReader> TableReader::tables(const std::string& key) const {
  ctx_->used.insert(path(key));
  std::vector<TableReader> out;
  toml::node* n = t_->get(key);
  if (!n) return out;
  toml::array* a = n->as_array();
  if (!a) fail(key, "must be an array of tables ([[" + path(key) + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    toml::table* t = a->get(i)->as_table();
    if (!t) fail(key, "must be an array of tables ([[" + path(key) + "]])");
    out.emplace_back(t, path(key) + "." + std::to_string(i) + ".", ctx_);
  }
  return out;
}

void apply_override(toml::table& root, const std::string& assignment, SceneContext& ctx) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  toml::node* cur = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    toml::node* next = nullptr;
    if (auto* t = cur->as_table()) {
      if (!t->contains(p)) t->insert_or_assign(p, toml::table{});
      next = t->get(p);
    } else if (auto* a = cur->as_array()) {
      char* end = nullptr;
      const long idx = std::strtol(p.c_str(), &end, 10);
      if (*end || idx < 0 || static_cast<std::size_t>(idx) >= a->size())
        throw InputError("--set " + key + ": no element '" + p + "' in that array");
      next = a->get(static_cast<std::size_t>(idx));
    }
    if (!next) throw InputError("--set " + key + ": '" + p + "' is not a table");
    cur = next;
  }
  toml::table* t = cur->as_table();
  if (!t) throw InputError("--set " + key + ": parent is not a table");
  try {
    toml::table parsed = toml::parse("v = " + value);
    t->insert_or_assign(parts.back(), *parsed.get("v"));
  } catch (const toml::parse_error&) {
    t->insert_or_assign(parts.back(), value);
  }
  ctx.overridden.insert(key);
}

namespace {

void walk(const toml::table& t, const std::string& prefix, const SceneContext& ctx) {
  for (const auto& [k, v] : t) {
    const std::string path = prefix + std::string(k.str());
    if (!ctx.used.count(path)) ctx.fail(path, "unknown key");
    if (const toml::table* sub = v.as_table()) walk(*sub, path + ".", ctx);
    if (const toml::array* a = v.as_array())
      for (std::size_t i = 0; i < a->size(); ++i)
        if (const toml::table* st = a->get(i)->as_table()) walk(*st, path + "." + std::to_string(i) + ".", ctx);
  }
}

}  // namespace

void reject_unknown_keys(const toml::table& root, const SceneContext& ctx) { walk(root, "", ctx); }

}  // namespace millsim
