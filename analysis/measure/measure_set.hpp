#pragma once
// One side of a comparison, whatever it came from: a run file, a lab folder, a
// `millsim measure` JSON, or a published table given as FILE.json#section
// (data/thesis/thesis-data.json#in_situ_2d).
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"
#include "measure/measurands.hpp"

namespace millsim::measure {

// A window shorter than this is warned about: its intervals describe the window, not the mill.
constexpr double kMinRevolutions = 20, kMinSamples = 1000;

struct MeasureSet {
  std::string label;
  nlohmann::json summary;                               // the shape of `millsim measure --json`
  std::map<std::string, std::vector<double>> samples;   // when computed here (runs, lab folders)
  std::optional<BodySeries> series;
  std::vector<Samples> measurands;
};

struct LoadOptions {
  std::string body;               // instrumented body in a run ("" = the first)
  std::optional<double> from;     // s; default: runs skip the spin-up (ramp + 2 s), lab data keep all
  double to = 1e300;
  bool y0_lowest_shell = true;
  std::uint64_t seed = 1;         // bootstrap
};

MeasureSet load_measure_set(const std::string& spec, const LoadOptions& opt);

}  // namespace millsim::measure
