#pragma once
// The mill's mean drive torque over the window and each mill part's share of it
// (docs/measurands.md, Drive torque), from a run's /mill/torque and part loads or a
// lab's torque.csv: the same code for both.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"

namespace millsim::measure {

struct DriveTorqueMean {
  std::string source;  // "run" or "torque.csv"
  std::size_t samples = 0;
  double mean = 0;     // N m
  std::vector<std::pair<std::string, double>> shares;  // part mean / total mean
};

// Over the samples with t in [from, to]. Throws InputError naming b.source when the
// body has no drive torque or the window holds none of its samples.
DriveTorqueMean drive_torque_mean(const BodySeries& b, double from, double to);

nlohmann::json to_json(const DriveTorqueMean& d);

}  // namespace millsim::measure
