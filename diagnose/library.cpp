#include "diagnose/library.hpp"

#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/load_scene.hpp"
#include "sweep/job.hpp"
#include "sweep/scene_hash.hpp"

namespace millsim::diagnose {

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string Setting::label() const {
  return effects.empty() ? "base" : joined_names(effects);
}

std::vector<std::string> Library::overrides(const Setting& s) const {
  std::vector<std::string> o;
  for (std::size_t i = 0; i < s.effects.size(); ++i) {
    const auto x = effect_overrides(*s.effects[i], s.strengths[i]);
    o.insert(o.end(), x.begin(), x.end());
  }
  return o;
}

sweep::Point Library::point_of(const Setting& s) const {
  nlohmann::json names = nlohmann::json::array(), strengths = nlohmann::json::array();
  for (std::size_t i = 0; i < s.effects.size(); ++i) {
    names.push_back(s.effects[i]->name);
    strengths.push_back(s.strengths[i]);
  }
  sweep::Point p;
  p.values = {nlohmann::json{{"effects", names}, {"strengths", strengths}, {"set", overrides(s)}}};
  return p;
}

Library::Library(const sweep::World& w, const std::string& scene, EffectsFile fx, const sweep::SessionOptions& o,
                 const std::atomic<bool>* stop, sweep::Keep keep)
    : fx_(std::move(fx)), scene_(std::filesystem::absolute(scene).lexically_normal().string()) {
  if (!std::filesystem::is_regular_file(scene_)) throw InputError(scene + ": no such scene file");
  // Every effect at both ends of its prior, so a misspelt key stops the diagnosis
  // before the first of its runs rather than after the library's hundredth.
  auto check = [&](const std::vector<std::string>& extra, const std::string& what) {
    std::vector<std::string> ov = fx_.sets;
    ov.insert(ov.end(), extra.begin(), extra.end());
    try {
      (void)load_scene(scene_, ov);
    } catch (const InputError& e) {
      throw InputError(fx_.source + ": " + what + ": " + e.what());
    }
  };
  check({}, "library.set");
  for (const Effect& e : fx_.effects) {
    check(effect_overrides(e, e.lo), "effects." + e.name + " at " + strength_text(e, e.lo));
    check(effect_overrides(e, e.hi), "effects." + e.name + " at " + strength_text(e, e.hi));
  }
  sweep::SweepPlan p;
  p.source = fx_.source;
  p.scene = scene_;
  p.sets = fx_.sets;
  sweep::Factor f;
  f.key = "setting";
  p.factors = {f};
  p.seeds = {1};
  p.measure.body = fx_.body;
  p.keep = keep;
  // What makes two libraries the same: the scene as it reads now, the runs' fixed
  // overrides and the body measured. Effects may be added or changed: each
  // strength is its own point, so a changed effect adds points and keeps the old.
  p.canonical = {{"kind", "diagnosis library"},
                 {"scene", scene_},
                 {"scene_fnv1a", sweep::fnv1a_hex(slurp(scene_))},
                 {"set", fx_.sets},
                 {"measure", {{"body", fx_.body}}},
                 {"keep", keep == sweep::Keep::Run ? "run" : "measurements"}};
  s_ = std::make_unique<sweep::Session>(w, std::move(p), o, "diagnosis library", stop);
  dir_ = std::filesystem::absolute(o.dir).lexically_normal().string();
}

int Library::size() const {
  int n = fx_.base_seeds;
  for (const Effect& e : fx_.effects)
    n += static_cast<int>(library_strengths(e, fx_.levels).size()) * (e.seeds > 0 ? e.seeds : fx_.seeds);
  return n;
}

sweep::Counts Library::build() {
  // Points first (one catalogue change each, with its own seeds), then every missing
  // run at once, so all the library's runs share the workers.
  std::vector<Setting> all = {Setting{}};
  for (const Effect& e : fx_.effects)
    for (double v : library_strengths(e, fx_.levels)) all.push_back(Setting{{&e}, {v}});
  std::vector<sweep::Point> pts;
  for (const Setting& s : all) {
    std::vector<std::string> names;
    for (const Effect* e : s.effects) names.push_back(e->name);
    s_->catalogue().add_points(s_->plan(), {point_of(s)}, "library", setting_seeds(fx_, names, s.strengths));
    pts.push_back(point_of(s));
  }
  return s_->run_points(pts, "library", {}, true);
}

std::vector<Library::Finished> Library::run(const Setting& setting, const std::vector<std::int64_t>& seeds,
                                            const std::string& origin, sweep::Counts* counts) {
  return run_batch({setting}, {seeds}, origin, counts).front();
}

std::vector<std::vector<Library::Finished>> Library::run_batch(const std::vector<Setting>& settings,
                                                               const std::vector<std::vector<std::int64_t>>& seeds,
                                                               const std::string& origin, sweep::Counts* counts) {
  // One catalogue change per setting (its own seeds), then their missing runs at once;
  // nothing else that is pending (an interrupted diagnosis's confirmation).
  std::vector<sweep::Point> pts;
  for (std::size_t k = 0; k < settings.size(); ++k) {
    s_->catalogue().add_points(s_->plan(), {point_of(settings[k])}, origin, seeds[k]);
    pts.push_back(point_of(settings[k]));
  }
  const sweep::Counts c = s_->run_points(pts, origin, {}, true);
  if (counts) *counts = c;
  std::map<std::string, std::int64_t> point_of_key;
  for (const auto& r : s_->catalogue().points()) point_of_key[nlohmann::json(r.values).dump()] = r.point;
  const std::vector<sweep::RunRow> rows = s_->catalogue().runs();
  std::vector<std::vector<Finished>> out(settings.size());
  for (std::size_t k = 0; k < settings.size(); ++k) {
    const std::int64_t point = point_of_key.at(nlohmann::json(point_of(settings[k]).values).dump());
    for (std::int64_t seed : seeds[k])
      for (const auto& r : rows)
        if (r.point == point && r.seed == seed && r.status == "done")
          out[k].push_back({r.run, r.seed, r.measure,
                            s_->plan().keep == sweep::Keep::Run ? dir_ + "/" + sweep::run_stem(r.run) + ".h5" : ""});
  }
  return out;
}

std::vector<LibraryRun> Library::runs() const {
  std::map<std::int64_t, std::pair<std::string, nlohmann::json>> points;
  for (const auto& r : s_->catalogue().points()) points[r.point] = {r.origin, r.values.at(0)};
  std::vector<LibraryRun> out;
  for (const auto& r : s_->catalogue().runs()) {
    if (r.status != "done") continue;
    const auto& [origin, v] = points.at(r.point);
    LibraryRun x;
    x.effects = v.at("effects").get<std::vector<std::string>>();
    x.strengths = v.at("strengths").get<std::vector<double>>();
    x.seed = r.seed;
    x.origin = origin;
    x.measure = r.measure;
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace millsim::diagnose
