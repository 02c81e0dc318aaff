#include "diagnose/effects.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "core/error.hpp"
#include "scene/table_reader.hpp"

namespace millsim::diagnose {

namespace {

double t_of(const Effect& e, double s) { return e.log ? std::log(s) : s; }

}  // namespace

double axis(const Effect& e, double s) {
  const double t0 = t_of(e, e.null_value);
  const double far = std::abs(t_of(e, e.lo) - t0) > std::abs(t_of(e, e.hi) - t0) ? t_of(e, e.lo) : t_of(e, e.hi);
  return (t_of(e, s) - t0) / (far - t0);
}

double strength_at(const Effect& e, double x) {
  const double t0 = t_of(e, e.null_value);
  const double far = std::abs(t_of(e, e.lo) - t0) > std::abs(t_of(e, e.hi) - t0) ? t_of(e, e.lo) : t_of(e, e.hi);
  const double t = t0 + x * (far - t0);
  return e.log ? std::exp(t) : t;
}

std::string joined_names(const std::vector<std::string>& names) {
  std::string l;
  for (const auto& n : names) l += (l.empty() ? "" : "+") + n;
  return l;
}

std::string joined_names(const std::vector<const Effect*>& effects) {
  std::vector<std::string> names;
  for (const Effect* e : effects) names.push_back(e->name);
  return joined_names(names);
}

std::string joined_families(const std::vector<const Effect*>& effects) {
  std::vector<std::string> names;
  for (const Effect* e : effects) names.push_back(e->family_name());
  return effects.empty() ? std::string("none") : joined_names(names);
}

std::string float_text(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string t = b;
  // TOML reads "1" as an integer; a float key needs the decimal point.
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

EffectsFile with_run_length(EffectsFile fx, double seconds) {
  std::erase_if(fx.sets, [](const std::string& s) { return s.rfind("simulation.duration=", 0) == 0; });
  fx.sets.push_back("simulation.duration=" + float_text(seconds));
  return fx;
}

std::string strength_text(const Effect& e, double s) {
  if (!e.integer) return float_text(s);
  char b[64];
  std::snprintf(b, sizeof b, "%lld", static_cast<long long>(std::llround(s)));
  return b;
}

std::vector<std::string> effect_overrides(const Effect& e, double s) {
  std::vector<std::string> o;
  const std::string v = strength_text(e, s);
  for (std::string x : e.sets) {
    for (std::size_t k; (k = x.find("{s}")) != std::string::npos;) x.replace(k, 3, v);
    o.push_back(x);
  }
  return o;
}

std::vector<double> library_strengths(const Effect& e, int levels) {
  std::vector<double> s;
  const double a = t_of(e, e.lo), b = t_of(e, e.hi);
  for (int k = 0; k < levels; ++k) {
    const double t = levels == 1 ? b : a + (b - a) * k / (levels - 1);
    double v = e.log ? std::exp(t) : t;
    if (e.integer) v = std::round(v);
    if (s.empty() || v != s.back()) s.push_back(v);
  }
  return s;
}

std::vector<std::int64_t> setting_seeds(const EffectsFile& fx, const std::vector<std::string>& effects,
                                        const std::vector<double>& strengths) {
  std::vector<std::int64_t> out;
  if (effects.empty()) {
    for (int k = 1; k <= fx.base_seeds; ++k) out.push_back(k);
    return out;
  }
  std::string key;
  for (std::size_t i = 0; i < effects.size(); ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", strengths[i]);
    key += effects[i] + "=" + b + ";";
  }
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  const std::int64_t first = 1000 + static_cast<std::int64_t>(h % 9890) * 100;
  int n = fx.seeds;
  if (effects.size() == 1)
    for (const Effect& e : fx.effects)
      if (e.name == effects[0] && e.seeds > 0) n = e.seeds;
  for (int k = 0; k < n; ++k) out.push_back(first + k);
  return out;
}

EffectsFile load_effects(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the effects file");
  std::ostringstream text;
  text << in.rdbuf();
  toml::table root;
  parse_toml(text.str(), path, root);
  SceneContext ctx;
  ctx.source = path;
  TableReader top(&root, "", &ctx);
  EffectsFile f;
  f.source = path;
  const TableReader lib = top.table("library");
  f.sets = lib.has("set") ? lib.strings("set") : std::vector<std::string>{};
  for (const auto& s : f.sets)
    if (s.find('=') == std::string::npos) lib.fail("set", "\"" + s + "\" is not key=value");
  f.body = lib.string("body", "");
  auto count = [&](const char* key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
    const std::int64_t n = lib.integer(key, fallback);
    if (n < lo || n > hi) lib.fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(n);
  };
  // Two strengths are the fewest that show a curve's bend with the null; two seeds
  // the fewest that measure the seed-to-seed spread at a point.
  f.levels = count("levels", 3, 2, 20);
  f.seeds = count("seeds", 2, 1, 100);
  f.base_seeds = count("base_seeds", 8, 2, 1000);
  // Three long runs are the fewest whose spread says anything about a slow part.
  f.long_seeds = lib.has("long_seeds") ? count("long_seeds", 0, 3, 1000) : 0;
  if (f.long_seeds > 0) {
    f.long_duration = lib.number("long_duration");
    if (!(f.long_duration > 0) || !std::isfinite(f.long_duration)) lib.fail("long_duration", "must be a positive number of seconds");
  } else if (lib.has("long_duration")) {
    lib.fail("long_duration", "needs long_seeds");
  }
  std::set<std::string> names;
  const auto effects = top.tables("effects");
  if (effects.empty()) top.fail("effects", "the file names no [[effects]]");
  for (std::size_t i = 0; i < effects.size(); ++i) {
    const TableReader& r = effects[i];
    Effect e;
    // Names and families are spelt in rankings joined by '+', beside "none" and "base".
    auto word = [](const std::string& w) { return w != "none" && w != "base" && w.find_first_of(" ,+\"") == std::string::npos; };
    const char* word_rule = "must be a word (not \"none\" or \"base\"; no spaces, commas or '+')";
    e.name = r.string("name");
    if (e.name.empty() || !word(e.name)) r.fail("name", word_rule);
    if (!names.insert(e.name).second) r.fail("name", "\"" + e.name + "\" is named twice");
    e.doc = r.string("doc");
    e.family = r.string("family", "");
    if (!word(e.family)) r.fail("family", word_rule);
    e.unit = r.string("unit", "");
    e.sets = r.strings("set");
    bool uses = false;
    for (const auto& s : e.sets) {
      if (s.find('=') == std::string::npos) r.fail("set", "\"" + s + "\" is not key=value");
      uses = uses || s.find("{s}") != std::string::npos;
    }
    if (!uses) r.fail("set", "no override uses the strength {s}");
    e.null_value = r.number("null");
    const toml::node* prior = r.raw("prior");
    const toml::array* a = prior ? prior->as_array() : nullptr;
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      r.fail("prior", "must be [lo, hi], two numbers");
    e.lo = (*a)[0].value<double>().value();
    e.hi = (*a)[1].value<double>().value();
    if (!(e.hi > e.lo) || !std::isfinite(e.lo) || !std::isfinite(e.hi)) r.fail("prior", "must be [lo, hi] with hi > lo");
    const std::string scale = r.string("scale", "linear");
    if (scale != "linear" && scale != "log") r.fail("scale", "must be \"linear\" or \"log\"");
    e.log = scale == "log";
    if (e.log && !(e.lo > 0 && e.null_value > 0)) r.fail("scale", "a log scale needs a positive null and prior");
    e.integer = r.has("integer") && r.integer("integer") != 0;
    if (r.has("seeds")) {
      const std::int64_t n = r.integer("seeds");
      if (n < 1 || n > 100) r.fail("seeds", "must be in [1, 100]");
      e.seeds = static_cast<int>(n);
    }
    if (e.null_value == e.lo && e.null_value == e.hi) r.fail("prior", "must reach beyond the null");
    // The axis is measured from the null to the prior's farther end: a null in the
    // middle of the prior is allowed (a two-sided error), at the far end it is not.
    if (std::abs(axis(e, e.lo)) < 1e-12 && std::abs(axis(e, e.hi)) < 1e-12) r.fail("prior", "must reach beyond the null");
    f.effects.push_back(std::move(e));
  }
  reject_unknown_keys(root, ctx);
  return f;
}

}  // namespace millsim::diagnose
