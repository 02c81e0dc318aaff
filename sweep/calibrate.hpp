#pragma once
// `millsim calibrate`: a few runs spent well. A space-filling start (the plan's
// Sobol or LHS design), then batches proposed by a Gaussian-process surrogate of
// the objective with expected improvement (sweep/surrogate.hpp), every run through
// the sweep session, so a calibration is catalogued, resumable and runs under MPI
// (docs/calibration.md).
#include <string>

#include <nlohmann/json.hpp>

#include "sweep/session.hpp"

namespace millsim::sweep {

struct CalibrateOptions {
  int budget = 60;         // runs, all seeds counted
  std::uint64_t seed = 1;  // the search's own draws
};

// The point's objective (docs/calibration.md, The objective): the sum over the
// target's measurands of (seed mean - target)^2 / (target variance + the
// simulation's seed-to-seed variance of that mean). NaN when no run of it is done.
struct PointScore {
  std::int64_t point = 0;
  double objective = NAN;
  int runs_done = 0, model_order_min = 0, overlaps_min = 0;
  nlohmann::json moments;  // measurand -> {mean, lo, hi, seed_sd, target, target_lo, target_hi, overlap}
};
std::vector<PointScore> score_points(Session& s);

// Runs the search to its budget (or a stop) and returns the calibration summary
// that calibrate writes to DIR/calibration.json.
nlohmann::json calibrate(Session& s, const CalibrateOptions& o);

}  // namespace millsim::sweep
