#include "diagnose/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "diagnose/features.hpp"
#include "diagnose/record.hpp"
#include "diagnose/report.hpp"
#include "measure/compare.hpp"
#include "measure/json_file.hpp"
#include "measure/measure_set.hpp"
#include "sweep/verdict.hpp"

namespace millsim::diagnose {

namespace {

nlohmann::json signals(const measure::MeasureSet& s) {
  nlohmann::json j = nlohmann::json::object();
  if (s.series) {
    const auto& b = *s.series;
    j["gyro"] = b.gyro.t.size();
    j["track"] = b.track.t.size();
    j["accelerometers"] = b.accel_1 ? b.accel_1->t.size() : 0;
    j["temperature"] = b.temperature ? b.temperature->size() : 0;
  } else {
    j["published_moments"] = true;
  }
  const auto& m = s.summary;
  j["drive_torque"] = m.contains("drive_torque") && !m["drive_torque"].contains("error");
  j["torque_per_part"] = m.contains("drive_torque") && m["drive_torque"].contains("shares") &&
                         !m["drive_torque"]["shares"].empty();
  j["whole_charge"] = m.contains("charge_motion") && !m["charge_motion"].contains("error");
  return j;
}

double mean_of(const std::vector<nlohmann::json>& runs, const char* section, const char* key) {
  double s = 0;
  int n = 0;
  for (const auto& r : runs)
    if (r.contains(section) && r[section].contains(key) && r[section][key].is_number()) {
      s += r[section][key].get<double>();
      ++n;
    }
  return n ? s / n : NAN;
}

nlohmann::json json_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The thesis's acceptance on the eight moments (leading overlaps), per run, against the lab.
std::vector<int> model_orders(const measure::MeasureSet& lab, const std::vector<nlohmann::json>& runs) {
  sweep::Target t;
  t.spec = lab.label;
  t.set = lab;
  for (const auto& q : measure::kMoments) t.measurands.push_back(std::string(q[0]) + "." + q[1]);
  std::vector<int> out;
  for (const auto& r : runs) {
    try {
      out.push_back(sweep::verdict(t, r)["model_order"].get<int>());
    } catch (const std::exception&) {
      // A lab without one of the eight (no gyro: no E_r) has no model order.
    }
  }
  return out;
}

nlohmann::json gaps_json(const std::vector<Gap>& g) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& x : g)
    j.push_back({{"measurand", x.name}, {"lab", x.lab}, {"model", x.model}, {"gap", x.gap}, {"sd", x.sd}, {"z", x.z},
                 {"p", x.p}, {"significant", x.significant}});
  return j;
}

}  // namespace

int confirmation_runs(const PipelineOptions& o) { return o.confirm_seeds; }

nlohmann::json diagnose_lab(Library& lib, const std::string& lab_spec, const std::string& out, const PipelineOptions& o,
                            const SlowNoise* slow) {
  const std::vector<LibraryRun> all = lib.runs();
  const Groups g = library_groups(all, lib.effects());
  // A record at least twice the library's runs is measured in pieces as long as they
  // are, so every estimator means the same on both sides (record.hpp).
  measure::MeasureSet lab = measure_record(lab_spec, g.window(), o.pieces);
  const Diagnosis d = diagnose(g, lib.effects(), lab.summary, lab_spec, o.fit, slow);

  nlohmann::json rep = to_json(d);
  rep["lab"] = lab_spec;
  rep["scene"] = lib.scene();
  rep["effects_file"] = lib.effects().source;
  rep["signals"] = signals(lab);
  rep["lab_pieces"] = lab.summary.contains("pieces")
                          ? nlohmann::json{{"count", lab.summary["pieces"]["count"]}, {"length_s", lab.summary["pieces"]["length_s"]},
                                           {"from_s", lab.summary["pieces"]["from_s"]}}
                          : nlohmann::json();
  std::vector<std::string> unused;
  for (const auto& f : features(lab.summary))
    if (std::find(d.names.begin(), d.names.end(), f.name) == d.names.end()) unused.push_back(f.name);
  rep["lab_measurands_not_in_library"] = unused;
  std::vector<nlohmann::json> base;
  for (const auto& r : all)
    if (r.origin == "library" && r.effects.empty() && r.seed >= 1 && r.seed <= lib.effects().base_seeds) base.push_back(r.measure);
  // The runs the responses and the noise model are fitted to; the catalogue also holds
  // confirmations and blind labs, which never enter them.
  std::size_t in_model = 0;
  for (const auto& grp : g.runs) in_model += grp.size();
  rep["library"] = {{"runs", in_model}, {"base_runs", base.size()}, {"catalogue_runs", all.size()},
                    {"dir", lib.session().catalogue().path()}};

  // The instrument's range: how much of the spin it hides, on both sides.
  rep["gyro"] = {{"lab_clip_fraction", lab.summary.contains("gyro_clip") ? lab.summary["gyro_clip"]["fraction_any_axis"] : nlohmann::json()},
                 {"base_clip_fraction", json_or_null(mean_of(base, "gyro_clip", "fraction_any_axis"))},
                 {"lab_E_r_mean", lab.summary.contains("E_r") ? lab.summary["E_r"]["mean"] : nlohmann::json()},
                 {"base_E_r_mean_through_gyro", json_or_null(mean_of(base, "E_r", "mean"))},
                 {"base_E_r_mean_unclipped", json_or_null(mean_of(base, "E_r_unclipped", "mean"))}};

  // Confirmation: the best model with an effect, at its fitted strength, on fresh seeds.
  const ModelFit* top = nullptr;
  for (const auto& f : d.ranking)
    if (!f.effects.empty()) {
      top = &f;
      break;
    }
  std::vector<nlohmann::json> best_runs;
  const std::vector<int> order_base = model_orders(lab, base);
  nlohmann::json conf = {{"model", top ? top->label() : ""}};
  const LabData& L = d.lab;
  if (top && o.confirm_seeds > 0) {
    Setting s;
    s.effects = top->effects;
    s.strengths = top->strength;
    for (std::size_t k = 0; k < s.effects.size(); ++k)
      if (s.effects[k]->integer) s.strengths[k] = std::round(s.strengths[k]);
    std::vector<std::int64_t> seeds;
    for (int k = 0; k < o.confirm_seeds; ++k) seeds.push_back(o.confirm_seed0 + k);
    for (const auto& f : lib.run(s, seeds, "confirm")) best_runs.push_back(f.measure);
    conf["strengths"] = s.strengths;
    conf["seeds"] = seeds;
    conf["runs_done"] = best_runs.size();
    std::vector<int> left_out;
    const std::vector<Gap> after = gaps_against(L, d.noise, best_runs, o.fit.alpha, &top->prediction, &left_out);
    conf["runs_left_out"] = left_out;
    const std::vector<int> order_after = model_orders(lab, best_runs);
    conf["gaps_after"] = gaps_json(after);
    conf["failing_before"] = failing(d.gaps);
    conf["failing_after"] = after.empty() ? nlohmann::json() : nlohmann::json(failing(after));
    conf["model_order_before"] = order_base;
    conf["model_order_after"] = order_after;
    double chi_before = 0, chi_after = 0;
    for (const auto& x : d.gaps) chi_before += x.z * x.z;
    for (const auto& x : after) chi_after += x.z * x.z;
    conf["sum_z2_before"] = chi_before;
    conf["sum_z2_after"] = after.empty() ? nlohmann::json() : nlohmann::json(chi_after);
  }
  rep["confirmation"] = conf;
  std::filesystem::create_directories(out);
  if (o.html) write_report(out, rep, lab.summary, base, best_runs);
  measure::write_json(out + "/report.json", rep);
  return rep;
}

}  // namespace millsim::diagnose
