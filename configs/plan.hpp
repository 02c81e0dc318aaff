#pragma once
// A configuration comparison (docs/2d-vs-3d.md): several mill configurations (planar
// 2D, the short mill in 3D, a 3D slice, the full 3D mill), each run over one list of
// mill speeds with replicated seeds. Each configuration is one sweep (sweep/plan.hpp)
// over drive.speed_percent_critical, in OUT/configs/NAME, so the sweep engine runs it
// (pool or MPI) and resumes it.
#include <cstdint>
#include <string>
#include <vector>

#include "sweep/plan.hpp"

namespace millsim::configs {

struct Config {
  std::string name;    // folder name and CSV key: letters, digits, '-' and '_'
  std::string label;   // for figures
  std::string scene;   // absolute
  std::vector<std::string> sets;  // the plan's sets, then the configuration's own
  int seeds = 0;       // replicates per speed
  std::vector<double> speeds;  // the plan's, or the configuration's own subset (a costly one)
};

struct ComparePlan {
  std::string source;
  std::vector<double> speeds;          // percent of critical, increasing
  std::vector<double> profile_speeds;  // drawn in the profile figure (subset of speeds)
  std::vector<Config> configs;
  // Critical speeds drawn on the figures, percent of N_c: the thesis's Table 5-1 for its lab
  // mill unless the plan gives [reference_speeds].
  std::vector<std::pair<std::string, double>> reference_speeds;
};

// Reads and checks the plan: every configuration's scene loads at the lowest and the
// highest speed. Throws InputError "PLAN: key: what" before any run.
ComparePlan load_compare_plan(const std::string& path);

// The sweep plan of one configuration, as TOML text: `millsim sweep` on it gives the
// same catalogue (it is written to OUT/configs/NAME/plan.toml).
std::string sweep_plan_text(const Config& c, const ComparePlan& p);

constexpr const char* kSpeedKey = "drive.speed_percent_critical";

}  // namespace millsim::configs
