#pragma once
// The run loop: settle with the mill at rest, then drive for the duration,
// handing the state to an observer at the output rates.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dynamics/workspace.hpp"

namespace millsim {

// Means over the steps since the last output sample (the drive torque and what the
// charge puts on each mill part), so that they hold every impact, not one step's.
struct IntervalMeans {
  double torque = 0;                // N m, drive torque
  std::vector<double> part_torque;  // N m, the motor's share for each part: -(moment on it about z)
  std::vector<Vec3> part_force;     // N, force of the charge on each part
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Charge, mill and energy at the output rate, with the interval's means.
  virtual void on_output(const MillModel& m, const MillState& s, const IntervalMeans& means) = 0;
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
  double work_in_at_measure = 0;  // J, the drive's work when the measurement window opened
  std::string failed;             // why the health watch stopped the run ("" if it did not)
  int max_escaped = 0;            // bodies outside the mill, the most at any output sample
  double max_overlap = 0;         // the largest overlap over the radius seen at an output sample
  bool measured = false;          // the run reached the window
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
