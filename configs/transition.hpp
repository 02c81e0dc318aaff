#pragma once
// Where a curve against mill speed changes character (thesis section 5.2, Fig. 5-6: the
// "transition speed" about which entropy, mean energy and fluctuation show critical
// behaviour). Read off the curve as the breakpoint of a continuous two-segment line
// fitted by least squares (a hinge: y = a + b (x - x0)_- + c (x - x0)_+), which finds a
// kink and, coarsely, a step. Its 95 % interval comes from a bootstrap over seeds: each
// replicate redraws, at every speed, that speed's seeds with replacement.
#include <cstdint>
#include <string>
#include <vector>

#include "configs/curves.hpp"

namespace millsim::configs {

struct Transition {
  double speed = 0;      // percent of critical; NaN when the curve has under 4 speeds
  double lo = 0, hi = 0; // 95 % bootstrap interval (NaN with a single seed everywhere)
  double slope_below = 0, slope_above = 0;  // per percent of critical
};

// The breakpoint over [x_1, x_{n-2}] (an interior one), searched on a 0.25 % grid.
double hinge_breakpoint(const std::vector<double>& x, const std::vector<double>& y, double* slope_below = nullptr,
                        double* slope_above = nullptr);

Transition transition_of(const Curve& c, std::uint64_t seed, int replicates = 2000);

// The first speed at which the curve's mean reaches `level` (linear between speeds);
// NaN if it never does. With its bootstrap interval as above.
Transition crossing_of(const Curve& c, double level, std::uint64_t seed, int replicates = 2000);

}  // namespace millsim::configs
