#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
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

}  // namespace millsim::apps
