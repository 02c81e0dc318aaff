#pragma once
// What a configuration comparison reads from each finished run's measure JSON: the
// whole charge's per-kg energies, entropy, power, centrifuged fraction and charge
// profile, and the instrumented body's thesis measurands per kg.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "configs/plan.hpp"
#include "sweep/catalogue.hpp"

namespace millsim::configs {

struct RunValues {
  std::string config;
  double speed = 0;  // percent of critical
  std::int64_t seed = 0;
  std::map<std::string, double> v;  // the quantities below; NaN where the run lacks one
  nlohmann::json occupancy;         // charge_motion's grid (null if absent)
  nlohmann::json configuration;     // the measure JSON's: body, charge, mill, planar
};

// The quantities, in report order: {key, JSON pointer in the measure JSON, unit, meaning}.
struct Quantity {
  std::string key, pointer, unit, meaning;
};
const std::vector<Quantity>& quantities();

// Every done run of one configuration's catalogue.
std::vector<RunValues> collect(const Config& c, const sweep::Catalogue& cat);

}  // namespace millsim::configs
