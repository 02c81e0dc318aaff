#pragma once
// How long the instrumented body rides rigidly with the shell, from its camera track
// (docs/measurands.md, Carried with the shell). Rolling resistance that brakes relative
// spin at any rate (constant, EPSD) locks a body into the bed more often than one that
// grows with the spin (viscous); the energies see the two alike (docs/diagnosis.md).
#include <cstddef>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"

namespace millsim::measure {

namespace carried_rule {
// The velocity is taken over +-3 camera samples (0.2 s at 30 Hz): a tracker error of
// sigma moves it by sigma sqrt(2) / 0.2 s, a fifth of what a single difference gives,
// while the shell turns 16 degrees, short beside a ride of a quarter turn.
inline constexpr int kHalfSpan = 3;
// Carried: within a quarter of the shell's speed omega R of the shell's own motion at
// the body's place (omega z x r); the bed's slow creep against the shell and the
// tracker's noise stay below it, a body rolling down the bed or in flight above it.
inline constexpr double kSlip = 0.25;  // times omega R
}  // namespace carried_rule

struct Carried {
  std::size_t samples = 0;  // track samples with both neighbours in the window
  double fraction = 0;      // of them, carried (NaN with none)
};

// Over track samples k with t_{k-h} and t_{k+h} in [from, to], h = kHalfSpan:
// v_k = (x_{k+h} - x_{k-h}) / (t_{k+h} - t_{k-h}), carried if
// |v_k - omega z x x_k| < kSlip omega R, omega = (mill_speed_percent / 100) sqrt(g / R).
Carried carried(const BodySeries& b, double from, double to, double g = 9.81);

nlohmann::json to_json(const Carried& c);

}  // namespace millsim::measure
