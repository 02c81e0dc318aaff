#include "run_estimate.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"

namespace millsim::apps {
namespace {

// Per body: model, state, a few history entries, contacts and scratch, measured
// on lab-3d as resident size over body count (about 2 kB), rounded up.
constexpr double kBytesPerBody = 4096;
constexpr double kWriterBuffers = 64.0 * 1024 * 1024;  // chunk buffers of every series, bounded by the writer
// The slowest measured one-core rate (lab-2d, 3.3e5 particle-steps/s: docs/performance.md).
constexpr double kParticleStepsPerSecond = 3e5;

std::string size(double b) {
  char buf[64];
  if (b < 1e6) std::snprintf(buf, sizeof buf, "%.3g kB", b / 1e3);
  else if (b < 1e9) std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  else std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  return buf;
}

std::string duration(double s) {
  char buf[64];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.3g s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.3g min", s / 60);
  else if (s < 2 * 86400) std::snprintf(buf, sizeof buf, "%.3g h", s / 3600);
  else std::snprintf(buf, sizeof buf, "%.3g days", s / 86400);
  return buf;
}

}  // namespace

RunEstimate estimate_run(const MillModel& m) {
  RunEstimate e;
  const double n = m.body_count();
  e.steps = (m.settle_time + m.duration) / m.dt;
  e.memory_bytes = n * kBytesPerBody + kWriterBuffers;
  const double samples = m.duration * m.output.rate + 1;
  const double per_body = m.output.charge == ChargeOutput::None
                              ? 0.0
                              : (3 + 4 + 3 + 3) * (m.output.precision == OutputPrecision::Float32 ? 4 : 8);
  const double instrumented = n - m.charge_count;
  e.output_bytes = (m.duration * m.output.charge_rate + 1) * n * per_body + m.duration * m.output.instrumented_rate * instrumented * 16 * 8 +
                   samples * 32 * 8;
  e.wall_s = e.steps * n / kParticleStepsPerSecond;
  return e;
}

std::string RunEstimate::line() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "estimate: %.3g steps, %s memory, run file up to %s, up to %s on one core", steps,
                size(memory_bytes).c_str(), size(output_bytes).c_str(), duration(wall_s).c_str());
  return buf;
}

void check_estimate(const RunEstimate& e, const std::string& out_dir) {
  const double ram = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (ram > 0 && e.memory_bytes > 0.8 * ram)
    throw InputError(e.line() + ": needs more than 80 % of this machine's " + size(ram) + " memory (--force runs it)");
  std::error_code ec;
  const auto space = std::filesystem::space(out_dir.empty() ? "." : out_dir, ec);
  if (!ec && e.output_bytes > static_cast<double>(space.available))
    throw InputError(e.line() + ": the run file may not fit in the " + size(static_cast<double>(space.available)) +
                     " free in " + (out_dir.empty() ? std::string(".") : out_dir) + " (--force runs it)");
  if (e.wall_s > 30 * 86400.0) throw InputError(e.line() + ": more than 30 days (--force runs it)");
}

}  // namespace millsim::apps
