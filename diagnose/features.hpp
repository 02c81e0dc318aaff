#pragma once
// The measurands a diagnosis compares, as one flat vector read from a measure
// JSON (the shape `millsim measure --json` writes), the same reader for a lab
// folder, a published table and a run. A measurand the JSON lacks is simply
// absent: the diagnosis uses those both sides have and says which.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace millsim::diagnose {

struct Feature {
  std::string name;   // "E_k.mean", "zones.cascade", "torque.mean_Nm", ...
  std::string group;  // "energy", "zones", "track", "gyro", "torque": for reports
  double value;
};

// Every measurand the JSON holds, in a fixed order. Kurtosis enters as its log
// (it is strictly positive and, over seeds, heavy-tailed); quantiles 10, 50, 90 %.
std::vector<Feature> features(const nlohmann::json& measure);
std::map<std::string, double> feature_map(const nlohmann::json& measure);

// The measurands whose name starts with one of the thesis's four energies, the
// eight moments of Table 4-7 first (the thesis's model order).
bool is_thesis_moment(const std::string& name);

// The window a measure JSON covers (s): the noise of a mean scales with 1/length.
double window_length(const nlohmann::json& measure);

}  // namespace millsim::diagnose
