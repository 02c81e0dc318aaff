#include "sweep/plan.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/load_scene.hpp"
#include "scene/table_reader.hpp"
#include "sweep/scene_hash.hpp"

namespace millsim::sweep {

nlohmann::json Factor::at(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  if (!is_range()) {
    const std::size_t i = std::min(values.size() - 1, static_cast<std::size_t>(u * values.size()));
    return values[i];
  }
  double v = log ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
  if (integer) return static_cast<std::int64_t>(std::llround(v));
  return v;
}

double Factor::unit(double value) const {
  if (hi == lo) return 0.5;
  return log ? (std::log(value) - std::log(lo)) / (std::log(hi) - std::log(lo)) : (value - lo) / (hi - lo);
}

std::string toml_text(const nlohmann::json& v) {
  if (v.is_string()) return nlohmann::json(v.get<std::string>()).dump();  // a JSON string is a TOML basic string
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  char b[40];
  // The shortest text that reads back as the same double, so the run gets exactly the
  // value the design chose and a person reads 0.005, not 0.0050000000000000001.
  const auto r = std::to_chars(b, b + sizeof b, v.get<double>());
  std::string s(b, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stay a float in TOML
  return s;
}

std::vector<std::string> run_overrides(const SweepPlan& plan, const Point& p, std::int64_t seed) {
  std::vector<std::string> o = plan.sets;
  for (std::size_t i = 0; i < plan.factors.size(); ++i) {
    // A compound value (built in code, never read from a plan file) carries its own
    // overrides: one diagnosis effect is a model switch plus a strength.
    if (p.values[i].is_object()) {
      for (const auto& s : p.values[i].at("set")) o.push_back(s.get<std::string>());
      continue;
    }
    o.push_back(plan.factors[i].key + "=" + toml_text(p.values[i]));
  }
  if (plan.keep == Keep::Reduced) o.push_back("output.charge=\"none\"");
  o.push_back("simulation.seed=" + std::to_string(seed));
  return o;
}

namespace {

nlohmann::json to_json(const toml::node& n, const TableReader& r, const std::string& key) {
  if (auto d = n.value_exact<double>()) return *d;
  if (auto i = n.value_exact<std::int64_t>()) return *i;
  if (auto s = n.value_exact<std::string>()) return *s;
  if (auto b = n.value_exact<bool>()) return *b;
  r.fail(key, "values must be numbers, strings or booleans");
}

Factor read_factor(const TableReader& f, DesignKind kind) {
  Factor x;
  x.key = f.string("key");
  if (x.key.empty() || x.key.find('=') != std::string::npos) f.fail("key", "must be a scene key such as contact.alpha");
  const toml::node* values = f.raw("values");
  const toml::node* range = f.raw("range");
  if (values && range) f.fail("range", "give either values or range, not both");
  if (values) {
    const toml::array* a = values->as_array();
    if (!a || a->empty()) f.fail("values", "must be a non-empty array");
    for (const auto& v : *a) x.values.push_back(to_json(v, f, "values"));
    if (f.has("scale") || f.has("levels") || f.has("integer")) f.fail("values", "scale, levels and integer go with range");
    return x;
  }
  if (!range) {
    if (kind == DesignKind::Table) {  // the table gives the values; a range is only for reports
      x.lo = x.hi = NAN;
      x.values.clear();
      return x;
    }
    f.fail("range", "missing: give values = [...] or range = [lo, hi]");
  }
  const toml::array* a = range->as_array();
  if (!a || a->size() != 2) f.fail("range", "must be [lo, hi]");
  const auto lo = a->get(0)->value<double>(), hi = a->get(1)->value<double>();
  if (!lo || !hi || !std::isfinite(*lo) || !std::isfinite(*hi)) f.fail("range", "must be two finite numbers");
  if (!(*hi >= *lo)) f.fail("range", "needs lo <= hi");
  x.lo = *lo;
  x.hi = *hi;
  const std::string scale = f.string("scale", "linear");
  if (scale != "linear" && scale != "log") f.fail("scale", "must be \"linear\" or \"log\"");
  x.log = scale == "log";
  if (x.log && !(x.lo > 0)) f.fail("range", "a log scale needs lo > 0");
  x.integer = f.integer("integer", 0) != 0;
  if (kind == DesignKind::Grid) {
    const std::int64_t lv = f.integer("levels", 0);
    if (lv < 1 || lv > 1000) f.fail("levels", "a grid over a range needs levels in [1, 1000]");
    x.levels = static_cast<int>(lv);
  } else if (f.has("levels")) {
    f.fail("levels", "only a grid design uses levels");
  }
  return x;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Loads the base scene with every override of one point, so an unknown key or a
// value the scene refuses stops the sweep before anything runs.
void check_point(const SweepPlan& plan, const Point& p, const std::string& what) {
  try {
    (void)load_scene(plan.scene, run_overrides(plan, p, plan.seeds.front()));
  } catch (const InputError& e) {
    throw InputError(plan.source + ": " + what + ": " + e.what());
  }
}

}  // namespace

SweepPlan load_plan_text(const std::string& text, const std::string& source, const std::string& base_dir) {
  toml::table root;
  parse_toml(text, source, root);
  SceneContext ctx;
  ctx.source = source;
  TableReader top(&root, "", &ctx);
  SweepPlan plan;
  plan.source = source;
  const std::string scene = top.string("scene");
  plan.scene = std::filesystem::path(scene).is_absolute() ? scene : (std::filesystem::path(base_dir) / scene).string();
  if (!std::filesystem::is_regular_file(plan.scene)) top.fail("scene", "no such file: " + plan.scene);
  plan.sets = top.has("set") ? top.strings("set") : std::vector<std::string>{};
  for (const auto& s : plan.sets)
    if (s.find('=') == std::string::npos) top.fail("set", "\"" + s + "\" is not key=value");

  const TableReader design = top.table("design");
  const std::string kind = design.string("kind", "grid");
  if (kind == "grid") plan.design.kind = DesignKind::Grid;
  else if (kind == "sobol") plan.design.kind = DesignKind::Sobol;
  else if (kind == "lhs") plan.design.kind = DesignKind::Lhs;
  else if (kind == "table") plan.design.kind = DesignKind::Table;
  else design.fail("kind", "must be \"grid\", \"sobol\", \"lhs\" or \"table\"");
  if (plan.design.kind == DesignKind::Sobol || plan.design.kind == DesignKind::Lhs) {
    const std::int64_t n = design.integer("points");
    if (n < 1 || n > 10000000) design.fail("points", "must be in [1, 1e7] (an empty design runs nothing)");
    plan.design.points = static_cast<int>(n);
  }
  if (plan.design.kind == DesignKind::Lhs) plan.design.seed = static_cast<std::uint64_t>(design.integer("seed", 1));
  if (plan.design.kind == DesignKind::Table) {
    const std::string t = design.string("table");
    plan.design.table = std::filesystem::path(t).is_absolute() ? t : (std::filesystem::path(base_dir) / t).string();
  }

  for (const TableReader& f : top.tables("factors")) plan.factors.push_back(read_factor(f, plan.design.kind));
  if (plan.factors.empty() && plan.design.kind != DesignKind::Grid)
    top.fail("factors", "a " + kind + " design needs at least one [[factors]]");
  for (std::size_t i = 0; i < plan.factors.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (plan.factors[i].key == plan.factors[j].key)
        top.fail("factors." + std::to_string(i) + ".key", "repeats factor " + std::to_string(j) + "'s key");

  if (const toml::node* s = top.raw("seeds")) {
    if (auto n = s->value_exact<std::int64_t>()) {
      if (*n < 1 || *n > 100000) top.fail("seeds", "a count must be in [1, 100000]");
      for (std::int64_t k = 1; k <= *n; ++k) plan.seeds.push_back(k);
    } else if (const toml::array* a = s->as_array()) {
      for (const auto& v : *a) {
        auto k = v.value_exact<std::int64_t>();
        if (!k) top.fail("seeds", "must be a count or a list of integers");
        plan.seeds.push_back(*k);
      }
      if (plan.seeds.empty()) top.fail("seeds", "an empty list runs nothing");
    } else {
      top.fail("seeds", "must be a count or a list of integers");
    }
  } else {
    plan.seeds = {1};
  }

  const TableReader measure = top.table("measure");
  plan.measure.body = measure.string("body", "");
  if (measure.has("from")) plan.measure.from = measure.number("from");
  if (measure.has("to")) plan.measure.to = measure.number("to");
  if (plan.measure.from && plan.measure.to && !(*plan.measure.to > *plan.measure.from))
    measure.fail("to", "must be after measure.from");
  if (measure.has("target")) {
    const std::string t = measure.string("target");
    const auto hash = t.find('#');
    const std::string file = t.substr(0, hash);
    const std::string full = std::filesystem::path(file).is_absolute() ? file : (std::filesystem::path(base_dir) / file).string();
    plan.measure.target = full + (hash == std::string::npos ? "" : t.substr(hash));
  }
  if (measure.has("measurands")) plan.measure.measurands = measure.strings("measurands");

  const std::string keep = top.string("keep", "measurements");
  if (keep == "run") plan.keep = Keep::Run;
  else if (keep == "reduced") plan.keep = Keep::Reduced;
  else if (keep == "measurements") plan.keep = Keep::None;
  else top.fail("keep", "must be \"run\", \"reduced\" or \"measurements\"");
  reject_unknown_keys(root, ctx);

  // What makes two plans the same sweep: the scene as it reads now, the fixed
  // overrides, the factors' keys, the measurement and what is kept. The design and
  // the seeds may grow; catalogue.cpp checks that they only add runs.
  nlohmann::json factors = nlohmann::json::array();
  for (const auto& f : plan.factors) factors.push_back(f.key);
  plan.canonical = {{"scene", scene},
                    {"scene_fnv1a", fnv1a_hex(read_file(plan.scene))},
                    {"set", plan.sets},
                    {"factors", factors},
                    {"measure",
                     {{"body", plan.measure.body},
                      {"from", plan.measure.from ? nlohmann::json(*plan.measure.from) : nlohmann::json()},
                      {"to", plan.measure.to ? nlohmann::json(*plan.measure.to) : nlohmann::json()},
                      {"target", measure.has("target") ? measure.string("target") : ""},
                      {"measurands", plan.measure.measurands}}},
                    {"keep", keep}};

  const std::vector<Point> points = design_points(plan);  // throws on a bad table
  if (points.empty()) top.fail("design", "is empty: no point to run");
  // Every list value and every range end, the others at the first point's values.
  for (std::size_t i = 0; i < plan.factors.size(); ++i) {
    const Factor& f = plan.factors[i];
    std::vector<nlohmann::json> probe = f.values;
    if (f.is_range() && std::isfinite(f.lo)) probe = {f.at(0), f.at(1)};
    for (const auto& v : probe) {
      Point p = points.front();
      p.values[i] = v;
      check_point(plan, p, "factors." + std::to_string(i) + " (" + f.key + " = " + toml_text(v) + ")");
    }
  }
  if (plan.design.kind == DesignKind::Table)
    for (std::size_t r = 0; r < points.size(); ++r)
      check_point(plan, points[r], plan.design.table + " row " + std::to_string(r + 2));
  if (plan.factors.empty()) check_point(plan, points.front(), "scene");
  return plan;
}

SweepPlan load_plan(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the plan");
  std::ostringstream s;
  s << in.rdbuf();
  return load_plan_text(s.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace millsim::sweep
