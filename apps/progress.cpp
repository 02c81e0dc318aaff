#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace millsim::apps {

ProgressReporter::ProgressReporter(std::string label) : label_(std::move(label)), tty_(::isatty(2)) {}

void ProgressReporter::update(const Progress& p) {
  const bool settling = p.sim_time < 0;
  // Progress over the whole run, settling included, so the ETA holds from the start.
  const double span = p.sim_end - p.sim_begin;
  const double frac = span > 0 ? std::clamp((p.sim_time - p.sim_begin) / span, 0.0, 1.0) : 1.0;
  const double ratio = p.wall > 0 ? (p.sim_time + 1e-300) / p.wall : 0;
  const double eta = frac > 0 ? p.wall * (1 - frac) / frac : 0;
  if (tty_) {
    const int width = 30, filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %s t=%.2f/%.2f s  ETA %.0f s  sim/wall %.3f   ", label_.c_str(), bar.c_str(),
                 settling ? "settling" : "", p.sim_time, p.sim_end, eta, settling ? 0.0 : ratio);
  } else if (p.wall - last_plain_ >= 10) {
    last_plain_ = p.wall;
    std::fprintf(stderr, "%s: %s t = %.2f of %.2f s, wall %.0f s, ETA %.0f s\n", label_.c_str(),
                 settling ? "settling," : "", p.sim_time, p.sim_end, p.wall, eta);
  }
  std::fflush(stderr);
}

void ProgressReporter::done() {
  if (tty_) std::fprintf(stderr, "\n");
}

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

CountProgress::CountProgress(std::string label, double total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), tty_(::isatty(2)), start_(now_s()) {}

void CountProgress::update(double done, double t) {
  const double wall = now_s() - start_, frac = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  const double rate = wall > 0 ? done / wall : 0, eta = frac > 0 ? wall * (1 - frac) / frac : 0;
  if (tty_) {
    const int width = 30, filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %.0f/%.0f %s  t=%.2f s  %.1f %s/s  ETA %.0f s   ", label_.c_str(), bar.c_str(), done,
                 total_, unit_.c_str(), t, rate, unit_.c_str(), eta);
  } else if (wall - last_ >= 10 || done >= total_) {
    last_ = wall;
    std::fprintf(stderr, "%s: %.0f of %.0f %s, t = %.2f s, %.1f %s/s, ETA %.0f s\n", label_.c_str(), done, total_,
                 unit_.c_str(), t, rate, unit_.c_str(), eta);
  }
  std::fflush(stderr);
}

void CountProgress::done() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace millsim::apps
