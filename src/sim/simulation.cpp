#include "sim/simulation.hpp"

#include <chrono>
#include <cmath>

#include "dynamics/energy.hpp"
#include "dynamics/step.hpp"
#include "sim/health_watch.hpp"

namespace millsim {

std::int64_t output_stride(const MillModel& m) {
  return std::max<std::int64_t>(1, std::llround(1.0 / (m.output.rate * m.dt)));
}
std::int64_t instrumented_stride(const MillModel& m) {
  return std::max<std::int64_t>(1, std::llround(1.0 / (m.output.instrumented_rate * m.dt)));
}

RunResult run_simulation(const MillModel& m, MillState& s, Workspace& ws, RunObserver* obs, const RunControl& ctl) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto last_report = t0;
  const std::int64_t settle_steps = std::llround(m.settle_time / m.dt);
  const std::int64_t drive_steps = std::llround(m.duration / m.dt);
  const std::int64_t stride = output_stride(m), istride = instrumented_stride(m);
  const std::int64_t end = settle_steps + drive_steps;
  RunResult r;
  r.workspace = &ws;
  IntervalMeans sum;
  std::int64_t sum_n = 0;
  const std::size_t parts = m.parts.size();
  auto clear_sum = [&] {
    sum.torque = 0;
    sum.part_torque.assign(parts, 0.0);
    sum.part_force.assign(parts, Vec3::Zero());
    sum_n = 0;
  };
  clear_sum();
  auto add_step = [&] {
    sum.torque += s.mill_torque;
    for (std::size_t p = 0; p < parts; ++p) {
      sum.part_torque[p] -= ws.parts[p].moment.z();
      sum.part_force[p] += ws.parts[p].force;
    }
    ++sum_n;
  };
  auto means = [&] {
    IntervalMeans mean = sum;
    const double inv = 1.0 / std::max<std::int64_t>(sum_n, 1);
    mean.torque *= inv;
    for (std::size_t p = 0; p < parts; ++p) {
      mean.part_torque[p] *= inv;
      mean.part_force[p] *= inv;
    }
    return mean;
  };

  auto drive_t0 = t0;
  auto at_drive_start = [&] {
    drive_t0 = Clock::now();
    // The books open when the drive starts; springs keep what settling left in them.
    EnergyLedger& e = s.energy;
    e.open();
    e.kinetic0 = kinetic_translational(m, s) + kinetic_rotational(m, s);
    e.potential0 = potential(m, s);
    e.elastic0 = e.elastic();
    if (obs) {
      obs->on_step(m, s, ws, 0);
      clear_sum();
      add_step();  // the drive start's sample is the step itself
      obs->on_output(m, s, means());
      clear_sum();
      if (m.charge_count < m.body_count()) obs->on_instrumented(m, s);
    }
  };
  if (s.step == settle_steps) at_drive_start();
  while (s.step < end) {
    if (ctl.stop && ctl.stop->load()) {
      r.interrupted = true;
      break;
    }
    if (ctl.progress && (r.steps & 63) == 0) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= 0.5) {
        last_report = now;
        Progress p;
        p.sim_time = s.time;
        p.sim_end = m.duration;
        p.sim_begin = -m.settle_time;
        p.wall = std::chrono::duration<double>(now - t0).count();
        ctl.progress(p);
      }
    }
    step(m, s, ws);
    ++r.steps;
    const std::int64_t k = s.step - settle_steps;  // steps since the drive started
    if (k == 0) {
      at_drive_start();
      continue;
    }
    if (k < 0) continue;
    ++r.driven_steps;
    add_step();
    if (!r.measured && s.time >= m.measure_from - 0.5 * m.dt) {
      r.measured = true;
      r.work_in_at_measure = s.energy.work_in;
    }
    if (obs) obs->on_step(m, s, ws, k);
    if (k % stride == 0) {
      const Health h = check_health(m, s);
      r.max_escaped = std::max(r.max_escaped, h.escaped);
      r.max_overlap = std::max(r.max_overlap, h.worst_overlap);
      r.failed = health_failure(m, s, h);
      if (!r.failed.empty()) break;
      if (obs) obs->on_output(m, s, means());
      clear_sum();
    }
    if (obs && k % istride == 0 && m.charge_count < m.body_count()) obs->on_instrumented(m, s);
  }
  const auto t1 = Clock::now();
  r.wall = std::chrono::duration<double>(t1 - t0).count();
  if (r.driven_steps > 0) r.driven_wall = std::chrono::duration<double>(t1 - drive_t0).count();
  return r;
}

}  // namespace millsim
