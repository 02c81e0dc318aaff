#pragma once
// `millsim calibrate`: a few runs spent well. A space-filling start (the plan's
// Sobol or LHS design), then batches proposed by a Gaussian-process surrogate of
// the objective with expected improvement (sweep/surrogate.hpp), every run through
// the sweep session, so a calibration is catalogued, resumable and runs under MPI
// (docs/calibration.md).
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "sweep/session.hpp"

namespace millsim::sweep {

struct CalibrateOptions {
  int budget = 60;         // runs, all seeds counted
  std::uint64_t seed = 1;  // the search's own draws
  int replicates = 4;      // seeds run at the first design point to measure the seed-to-seed spread
};

// The seeds a calibration runs at its first design point: the plan's and more, to `replicates`.
std::vector<std::int64_t> replicate_seeds(const SweepPlan& plan, int replicates);

// The point's objective (docs/calibration.md, The objective): the sum over the
// target's measurands of (seed mean - target)^2 / (target variance + the
// simulation's seed-to-seed variance of that mean). The seed-to-seed variance is
// pooled over every point with two or more finished seeds (the replicates); with
// none, each run's own interval stands in (optimistic: docs/calibration.md).
// NaN when no run of the point is done.
struct PointScore {
  std::int64_t point = 0;
  double objective = NAN;
  int runs_done = 0, model_order_min = 0, overlaps_min = 0;
  nlohmann::json moments;  // measurand -> {mean, lo, hi, seed_sd, target, target_lo, target_hi, overlap}
};
struct SeedNoise {
  std::map<std::string, double> sd;  // measurand -> pooled seed-to-seed standard deviation
  int dof = 0;
};
SeedNoise seed_noise(Session& s);
std::vector<PointScore> score_points(Session& s);

// Runs the search to its budget (or a stop) and returns the calibration summary
// that calibrate writes to DIR/calibration.json.
nlohmann::json calibrate(Session& s, const CalibrateOptions& o);

}  // namespace millsim::sweep
