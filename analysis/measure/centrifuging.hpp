#pragma once
// Which part of the charge centrifuges: rides round with the shell instead of tumbling.
// A tumbling body's polar angle about the mill axis swings back and forth (it circulates
// about the charge's own centre, which lies off the axis), so over whole revolutions it
// gains nothing; a centrifuged body gains what the mill gains. Per charge body
//   turn ratio = (unwrapped polar angle gained) / (mill angle gained)
// over the window, and the body centrifuges when its ratio is at least 1/2 and it never
// comes nearer the axis than half the mill's radius. The second condition is needed: a
// body thrown from a high shoulder can fly over the axis and land past the bottom,
// gaining a whole turn per cycle without riding with the shell (one layer of balls at
// 55 % critical does it for a fifth of its charge).
#include <nlohmann/json.hpp>

#include "measure/charge_series.hpp"

namespace millsim::measure {

constexpr double kCentrifugedTurnRatio = 0.5;
constexpr double kCentrifugedMinRadius = 0.5;  // of the mill's radius

struct Centrifuging {
  double fraction = 0;          // of the charge bodies: ratio >= kCentrifugedTurnRatio, r >= kCentrifugedMinRadius R throughout
  double orbiting = 0;          // of the charge bodies: the ratio alone (fliers over the axis included)
  double mean_turn_ratio = 0;   // over the charge bodies
  double revolutions = 0;       // the mill's, over the window
  int bodies = 0;
};

// Over the per-body samples with from <= t <= to. Throws InputError naming the run when
// the run has no /mill/angle or the mill turns less than one revolution in the window
// (a ratio over part of a revolution reads a body's swing as a turn).
Centrifuging centrifuging(const ChargeSeries& c, double from, double to);

nlohmann::json to_json(const Centrifuging& c);

}  // namespace millsim::measure
