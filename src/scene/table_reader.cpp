#include "scene/table_reader.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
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

int TableReader::int32(const std::string& key, std::optional<int> fallback) const {
  const std::int64_t v = integer(key, fallback ? std::optional<std::int64_t>(*fallback) : std::nullopt);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    fail(key, "is out of range (got " + std::to_string(v) + ")");
  return static_cast<int>(v);
}

bool TableReader::boolean(const std::string& key, std::optional<bool> fallback) const {
  ctx_->used.insert(path(key));
  const toml::node* n = t_->get(key);
  if (!n) {
    if (!fallback) fail(key, "missing (true or false is required)");
    t_->insert_or_assign(key, *fallback);
    return *fallback;
  }
  // 1 and 0 too: the scene's older switches (gyro.saturate) are integers, and --set reads both.
  if (auto b = n->value_exact<bool>()) return *b;
  if (auto i = n->value_exact<std::int64_t>(); i && (*i == 0 || *i == 1)) return *i == 1;
  fail(key, "must be true or false");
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

const toml::node* TableReader::raw(const std::string& key) const {
  ctx_->used.insert(path(key));
  return t_->get(key);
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

namespace {

// "interactions[birch,steel]" -> ("interactions", "birch,steel"); "interactions" -> (itself, none).
std::pair<std::string, std::optional<std::string>> split_selector(const std::string& seg) {
  const auto open = seg.find('[');
  if (open == std::string::npos || seg.back() != ']') return {seg, std::nullopt};
  return {seg.substr(0, open), seg.substr(open + 1, seg.size() - open - 2)};
}

std::string trimmed(std::string s) {
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// An element of an array of tables is picked by its index, by "*" (every one), by
// its `name`, or, for interactions, by its two materials in either order.
bool selects(const toml::node& el, std::size_t index, const std::string& sel) {
  if (sel == "*") return true;
  char* end = nullptr;
  const long idx = std::strtol(sel.c_str(), &end, 10);
  if (!sel.empty() && !*end) return idx >= 0 && static_cast<std::size_t>(idx) == index;
  const toml::table* t = el.as_table();
  if (!t) return false;
  if (auto name = t->get_as<std::string>("name"); name && name->get() == sel) return true;
  const auto comma = sel.find(',');
  const toml::array* mats = t->get_as<toml::array>("materials");
  if (comma == std::string::npos || !mats || mats->size() != 2) return false;
  const std::string a = trimmed(sel.substr(0, comma)), b = trimmed(sel.substr(comma + 1));
  const auto* m0 = mats->get_as<std::string>(0);
  const auto* m1 = mats->get_as<std::string>(1);
  if (!m0 || !m1) return false;
  return (m0->get() == a && m1->get() == b) || (m0->get() == b && m1->get() == a);
}

void assign(toml::table& t, const std::string& leaf, const std::string& value) {
  try {
    toml::table parsed = toml::parse("v = " + value);
    t.insert_or_assign(leaf, *parsed.get("v"));
  } catch (const toml::parse_error&) {
    t.insert_or_assign(leaf, value);
  }
}

// Walks parts[i..] from cur and sets the leaf in every table the selectors reach;
// returns how many it set.
// The resolved path (indices, no selectors) of each key set goes into ctx, so an
// error in it names the --set that put it there.
int set_at(toml::node* cur, const std::vector<std::string>& parts, std::size_t i, const std::string& key,
           const std::string& value, const std::string& resolved, SceneContext& ctx) {
  if (i + 1 == parts.size()) {
    toml::table* t = cur->as_table();
    if (!t) throw InputError("--set " + key + ": parent is not a table");
    assign(*t, parts.back(), value);
    ctx.overridden.insert(resolved + parts.back());
    return 1;
  }
  auto [name, sel] = split_selector(parts[i]);
  if (!sel && cur->as_array()) sel = name;  // "interactions.0": the segment after an array is its selector
  toml::node* next = cur;
  if (toml::table* t = cur->as_table()) {
    if (!t->contains(name)) {
      if (sel) throw InputError("--set " + key + ": no array '" + name + "'");
      t->insert_or_assign(name, toml::table{});
    }
    next = t->get(name);
    if (!sel) return set_at(next, parts, i + 1, key, value, resolved + name + ".", ctx);
  } else if (!cur->as_array()) {
    throw InputError("--set " + key + ": '" + parts[i] + "' is not a table");
  }
  toml::array* a = next->as_array();
  if (!a) throw InputError("--set " + key + ": '" + name + "' is not an array of tables");
  int n = 0;
  for (std::size_t k = 0; k < a->size(); ++k)
    if (selects(*a->get(k), k, *sel))
      n += set_at(a->get(k), parts, i + 1, key, value,
                  resolved + (cur->as_array() ? "" : name + ".") + std::to_string(k) + ".", ctx);
  if (n == 0) throw InputError("--set " + key + ": no element '" + *sel + "' in that array");
  return n;
}

}  // namespace

// Keys are dotted paths; an array of tables takes an index, "*", a name or a
// material pair: interactions.0.kn, interactions.*.friction,
// interactions[birch,steel].friction, mill.parts[shell].material.
void apply_override(toml::table& root, const std::string& assignment, SceneContext& ctx) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  // Split on dots outside brackets (a material name may not hold a dot, but keep it simple and safe).
  std::string cur;
  int depth = 0;
  for (char ch : key) {
    if (ch == '[') ++depth;
    if (ch == ']') --depth;
    if (ch == '.' && depth == 0) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  parts.push_back(cur);
  for (const auto& p : parts)
    if (p.empty()) throw InputError("--set " + key + ": empty key segment");
  set_at(&root, parts, 0, key, value, "", ctx);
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

void parse_toml(const std::string& text, const std::string& source, toml::table& out) {
  try {
    out = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(o.str());
  }
}

void parse_toml_file(const std::string& path, toml::table& out) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::ostringstream text;
  text << in.rdbuf();
  parse_toml(text.str(), path, out);
}

void reject_unknown_keys(const toml::table& root, const SceneContext& ctx) { walk(root, "", ctx); }

}  // namespace millsim
