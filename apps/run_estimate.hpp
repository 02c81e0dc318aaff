#pragma once
// What a run will cost, from the model alone, printed before it starts and
// checked against the machine: a run that cannot fit in memory or on disk, or
// that would take longer than a month, is refused unless --force.
#include <string>

#include "model/model.hpp"

namespace millsim::apps {

struct RunEstimate {
  double steps = 0;          // settle + driven
  double memory_bytes = 0;   // the engine's state and scratch, and the writer's chunk buffers
  double output_bytes = 0;   // the run file before compression (an upper bound)
  double wall_s = 0;         // one core at the measured rate (docs/performance.md)
  std::string line() const;  // "estimate: 1.2e5 steps, 40 MB memory, ..."
};

RunEstimate estimate_run(const MillModel& m);

// Throws InputError naming what is exceeded (and --force) when the estimate is beyond
// the machine: memory over 80 % of physical RAM, output over the free space of
// out_dir, or more than 30 days of wall time.
void check_estimate(const RunEstimate& e, const std::string& out_dir);

}  // namespace millsim::apps
