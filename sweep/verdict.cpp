#include "sweep/verdict.hpp"

#include "core/error.hpp"
#include "measure/compare.hpp"

namespace millsim::sweep {
namespace {

std::vector<std::string> all_moments() {
  std::vector<std::string> m;
  for (const auto& q : measure::kMoments) m.push_back(std::string(q[0]) + "." + q[1]);
  return m;
}

}  // namespace

Moment moment(const nlohmann::json& s, const std::string& name) {
  const auto dot = name.find('.');
  const std::string q = name.substr(0, dot), which = name.substr(dot + 1);
  const nlohmann::json& e = s.at(q);
  // The interval that accounts for correlated samples where there is one, as compare decides.
  const nlohmann::json& ci = e.contains("correlated") ? e["correlated"][which + "_ci95"] : e[which + "_ci95"];
  return {e.at(which).get<double>(), ci[0].get<double>(), ci[1].get<double>()};
}

std::optional<Target> load_target(const SweepPlan& plan) {
  if (plan.measure.target.empty()) {
    if (!plan.measure.measurands.empty())
      throw InputError(plan.source + ": measure.measurands: needs measure.target to be judged against");
    return std::nullopt;
  }
  Target t;
  t.spec = plan.measure.target;
  try {
    t.set = measure::load_measure_set(t.spec, measure::LoadOptions{});
  } catch (const std::exception& e) {
    throw InputError(plan.source + ": measure.target: " + e.what());
  }
  const std::vector<std::string> known = all_moments();
  t.measurands = plan.measure.measurands.empty() ? known : plan.measure.measurands;
  for (const auto& m : t.measurands) {
    if (std::find(known.begin(), known.end(), m) == known.end())
      throw InputError(plan.source + ": measure.measurands: unknown measurand '" + m +
                       "' (E_p, E_k, E_r, p_W_per_kg with .mean or .sd)");
    try {
      (void)moment(t.set.summary, m);
    } catch (const std::exception&) {
      throw InputError(plan.source + ": measure.target: " + t.spec + " has no " + m + " with its _ci95");
    }
  }
  return t;
}

nlohmann::json verdict(const Target& t, const nlohmann::json& run_measure) {
  measure::MeasureSet run;
  run.label = "run";
  run.summary = run_measure;
  const nlohmann::json c = measure::compare_pair(t.set, run);
  nlohmann::json v = {{"overlap", nlohmann::json::object()}, {"z", nlohmann::json::object()}};
  int order = 0, overlaps = 0;
  bool leading = true;
  double objective = 0;
  for (const auto& m : t.measurands) {
    const bool o = c[m]["overlap"].get<bool>();
    const double z = c[m]["standardized_difference"].get<double>();
    v["overlap"][m] = o;
    v["z"][m] = z;
    overlaps += o;
    leading = leading && o;
    order += leading;
    objective += z * z;
  }
  v["model_order"] = order;
  v["overlaps"] = overlaps;
  v["objective"] = objective;
  return v;
}

}  // namespace millsim::sweep
