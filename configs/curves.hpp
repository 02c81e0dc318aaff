#pragma once
// Runs -> curves: per configuration and quantity, the seeds' mean at each speed with a
// 95 % Student-t interval over the seeds (the seed-to-seed spread is the honest error of
// a run's pooled charge statistics, whose samples are strongly correlated in time).
#include <map>
#include <string>
#include <vector>

#include "configs/run_values.hpp"

namespace millsim::configs {

struct CurvePoint {
  double speed = 0;
  double mean = 0, lo = 0, hi = 0;  // NaN interval with one seed
  int n = 0;                        // seeds with a value
  std::vector<double> values;       // per seed, for the bootstrap
};

using Curve = std::vector<CurvePoint>;  // increasing speed; speeds without a value left out

// curves[quantity key]
std::map<std::string, Curve> curves_of(const std::vector<RunValues>& runs);

}  // namespace millsim::configs
