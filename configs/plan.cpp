#include "configs/plan.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/load_scene.hpp"
#include "scene/table_reader.hpp"

namespace millsim::configs {
namespace {

std::vector<double> numbers(const TableReader& t, const std::string& key) {
  std::vector<double> out;
  const toml::node* n = t.raw(key);
  const toml::array* a = n ? n->as_array() : nullptr;
  if (!a) t.fail(key, "must be a list of numbers");
  for (const auto& v : *a) {
    auto d = v.value<double>();
    if (!d) t.fail(key, "must be a list of numbers");
    out.push_back(*d);
  }
  return out;
}

std::string quoted(const std::string& s) { return nlohmann::json(s).dump(); }

}  // namespace

ComparePlan load_compare_plan(const std::string& path) {
  toml::table root;
  parse_toml_file(path, root);
  SceneContext ctx;
  ctx.source = path;
  TableReader top(&root, "", &ctx);
  const std::filesystem::path base = std::filesystem::absolute(path).parent_path();
  ComparePlan p;
  p.source = path;
  p.speeds = numbers(top, "speeds");
  if (p.speeds.size() < 4) top.fail("speeds", "needs at least 4 speeds (a transition is read from the curve)");
  for (std::size_t i = 0; i < p.speeds.size(); ++i) {
    if (!(p.speeds[i] > 0 && p.speeds[i] < 1000)) top.fail("speeds", "must be percentages of critical in (0, 1000)");
    if (i > 0 && !(p.speeds[i] > p.speeds[i - 1])) top.fail("speeds", "must increase");
  }
  p.profile_speeds = top.has("profile_speeds") ? numbers(top, "profile_speeds") : std::vector<double>{};
  for (double s : p.profile_speeds)
    if (std::find(p.speeds.begin(), p.speeds.end(), s) == p.speeds.end())
      top.fail("profile_speeds", "each must be one of speeds");
  const std::int64_t seeds = top.integer("seeds", 2);
  if (seeds < 1 || seeds > 1000) top.fail("seeds", "must be in [1, 1000]");
  const std::vector<std::string> sets = top.has("set") ? top.strings("set") : std::vector<std::string>{};
  const std::vector<TableReader> cs = top.tables("configs");
  if (cs.empty()) top.fail("configs", "needs at least one [[configs]]");
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const TableReader& t = cs[k];
    Config c;
    c.name = t.string("name");
    if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") != std::string::npos)
      t.fail("name", "must be letters, digits, '-' or '_' (it names a folder)");
    for (const Config& o : p.configs)
      if (o.name == c.name) t.fail("name", "\"" + c.name + "\" is used twice");
    c.label = t.string("label", c.name);
    const std::string scene = t.string("scene");
    c.scene = (std::filesystem::path(scene).is_absolute() ? std::filesystem::path(scene) : base / scene).lexically_normal().string();
    if (!std::filesystem::is_regular_file(c.scene)) t.fail("scene", "no such file: " + c.scene);
    c.sets = sets;
    if (t.has("set"))
      for (const auto& s : t.strings("set")) c.sets.push_back(s);
    for (const auto& s : c.sets)
      if (s.find('=') == std::string::npos) t.fail("set", "\"" + s + "\" is not key=value");
    const std::int64_t own = t.integer("seeds", seeds);
    if (own < 1 || own > 1000) t.fail("seeds", "must be in [1, 1000]");
    c.seeds = static_cast<int>(own);
    c.speeds = p.speeds;
    if (t.has("speeds")) {
      c.speeds = numbers(t, "speeds");
      for (std::size_t i = 0; i < c.speeds.size(); ++i) {
        if (std::find(p.speeds.begin(), p.speeds.end(), c.speeds[i]) == p.speeds.end())
          t.fail("speeds", "each must be one of the plan's speeds (curves share their speeds)");
        if (i > 0 && !(c.speeds[i] > c.speeds[i - 1])) t.fail("speeds", "must increase");
      }
      if (c.speeds.size() < 4) t.fail("speeds", "needs at least 4 speeds");
    }
    p.configs.push_back(c);
  }
  if (top.has("reference_speeds")) {
    const TableReader r = top.table("reference_speeds");
    const toml::node* node = top.raw("reference_speeds");
    if (!node->as_table()) top.fail("reference_speeds", "must be a table of name = percent");
    for (const auto& [k, v] : *node->as_table()) {
      (void)v;
      p.reference_speeds.emplace_back(std::string(k.str()), r.positive(std::string(k.str())));
    }
  } else {
    // Table 5-1: Davis, Rose, Watanabe and Hooke for the lab mill (data/thesis/thesis-data.json).
    p.reference_speeds = {{"Davis", 100}, {"Rose", 104}, {"Watanabe", 117}, {"Hooke", 155}};
  }
  reject_unknown_keys(root, ctx);
  // Each configuration through the sweep plan reader: it loads the scene at every speed.
  for (std::size_t k = 0; k < p.configs.size(); ++k) {
    const Config& c = p.configs[k];
    (void)sweep::load_plan_text(sweep_plan_text(c, p), path + ": configs." + std::to_string(k) + " (" + c.name + ")",
                                base.string());
  }
  return p;
}

std::string sweep_plan_text(const Config& c, const ComparePlan& p) {
  std::ostringstream o;
  o << "# Written by millsim compare-configs from " << p.source << " (configuration " << c.name << ").\n";
  o << "scene = " << quoted(c.scene) << "\n";
  o << "set = [";
  for (std::size_t i = 0; i < c.sets.size(); ++i) o << (i ? ", " : "") << quoted(c.sets[i]);
  o << "]\nseeds = " << c.seeds << "\nkeep = \"measurements\"\n\n[[factors]]\nkey = \"" << kSpeedKey << "\"\nvalues = [";
  for (std::size_t i = 0; i < c.speeds.size(); ++i) o << (i ? ", " : "") << sweep::toml_text(c.speeds[i]);
  o << "]\n";
  return o.str();
}

}  // namespace millsim::configs
