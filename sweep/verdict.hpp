#pragma once
// A run's measurands judged against a target (a lab folder, a measure JSON or a
// published table): the thesis's acceptance rule (intervals overlap) and the
// standardized differences the calibration's objective sums.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/measure_set.hpp"
#include "sweep/plan.hpp"

namespace millsim::sweep {

struct Target {
  std::string spec;
  measure::MeasureSet set;
  std::vector<std::string> measurands;  // in the order the model order counts them
};

// None when the plan has no target; InputError naming the plan key when the
// target or one of its measurands cannot be read (before any run starts).
std::optional<Target> load_target(const SweepPlan& plan);

// {"overlap": {m: bool}, "z": {m: z}, "model_order": leading overlaps in the
// target's order, "overlaps": how many overlap, "objective": sum of z^2}.
nlohmann::json verdict(const Target& t, const nlohmann::json& run_measure);

// "E_p.mean" -> the value and its decision interval in a measure JSON.
struct Moment {
  double value, lo, hi;
};
Moment moment(const nlohmann::json& summary, const std::string& name);

}  // namespace millsim::sweep
