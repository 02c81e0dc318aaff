#pragma once
// The run loop: settle with the mill at rest, then drive for the duration,
// handing the state to an observer at the output rates.
#include <atomic>
#include <cstdint>
#include <functional>

#include "dynamics/workspace.hpp"

namespace millsim {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Charge, mill and energy at the output rate; `torque_mean` is the drive
  // torque averaged over the steps since the last call (N m).
  virtual void on_output(const MillModel& m, const MillState& s, double torque_mean) = 0;
  // Instrumented bodies at their own (higher) rate.
  virtual void on_instrumented(const MillModel& m, const MillState& s) = 0;
  // Every step from the drive start (step_index 0) on: virtual instruments sample here.
  virtual void on_step(const MillModel&, const MillState&, const Workspace&, std::int64_t /*step_index*/) {}
};

struct Progress {
  double sim_time = 0, sim_end = 0;  // s, negative while settling
  double sim_begin = 0;              // s, -settle_time: where the run started
  double wall = 0;                   // s since the start
};

struct RunResult {
  std::int64_t steps = 0;
  double wall = 0;          // s
  // The driven phase alone (from the drive start to the end, outputs included):
  // what speed comparisons with other codes time.
  std::int64_t driven_steps = 0;
  double driven_wall = 0;   // s
  bool interrupted = false;
  Workspace* workspace = nullptr;
};

struct RunControl {
  std::function<void(const Progress&)> progress;  // called about every 0.5 s of wall time
  const std::atomic<bool>* stop = nullptr;        // set by a signal handler
};

// Strides, in steps, of the two outputs (at least 1).
std::int64_t output_stride(const MillModel& m);
std::int64_t instrumented_stride(const MillModel& m);

RunResult run_simulation(const MillModel& m, MillState& s, Workspace& ws, RunObserver* obs, const RunControl& ctl);

}  // namespace millsim
