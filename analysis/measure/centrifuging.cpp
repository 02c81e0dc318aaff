#include "measure/centrifuging.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace millsim::measure {

Centrifuging centrifuging(const ChargeSeries& c, double from, double to) {
  if (c.mill_angle.size() != c.t.size()) throw InputError(c.source + ": centrifuging needs /mill/angle");
  std::size_t k0 = c.t.size(), k1 = 0;
  for (std::size_t k = 0; k < c.t.size(); ++k)
    if (c.t[k] >= from && c.t[k] <= to) {
      k0 = std::min(k0, k);
      k1 = k;
    }
  Centrifuging out;
  out.revolutions = k0 < k1 ? std::abs(c.mill_angle[k1] - c.mill_angle[k0]) / (2 * M_PI) : 0;
  if (out.revolutions < 1) {
    std::ostringstream m;
    m.precision(3);
    m << c.source << ": centrifuging: the mill turns " << out.revolutions << " revolutions in the window; at least 1 is needed";
    throw InputError(m.str());
  }
  const double mill_gain = c.mill_angle[k1] - c.mill_angle[k0];
  int centrifuged = 0, orbiting = 0;
  double ratio_sum = 0;
  for (std::size_t i = 0; i < c.n; ++i) {
    if (c.instrumented[i] != 0) continue;
    // Unwrapped: consecutive samples are far less than half a turn apart at any mill speed.
    double gain = 0, prev = std::atan2(c.pos(k0, i).y(), c.pos(k0, i).x());
    double r_min = std::hypot(c.pos(k0, i).x(), c.pos(k0, i).y());
    for (std::size_t k = k0 + 1; k <= k1; ++k) {
      const double a = std::atan2(c.pos(k, i).y(), c.pos(k, i).x());
      gain += std::remainder(a - prev, 2 * M_PI);
      prev = a;
      r_min = std::min(r_min, std::hypot(c.pos(k, i).x(), c.pos(k, i).y()));
    }
    const double ratio = gain / mill_gain;
    ratio_sum += ratio;
    orbiting += ratio >= kCentrifugedTurnRatio;
    centrifuged += ratio >= kCentrifugedTurnRatio && r_min >= kCentrifugedMinRadius * c.mill_radius;
    ++out.bodies;
  }
  if (out.bodies == 0) throw InputError(c.source + ": centrifuging: no charge bodies");
  out.fraction = static_cast<double>(centrifuged) / out.bodies;
  out.orbiting = static_cast<double>(orbiting) / out.bodies;
  out.mean_turn_ratio = ratio_sum / out.bodies;
  return out;
}

nlohmann::json to_json(const Centrifuging& c) {
  return {{"definition", "a charge body centrifuges when its polar angle about the mill axis gains at least half what "
                         "the mill's angle gains over the window (turn ratio >= 0.5) and it never comes nearer the axis "
                         "than R/2; orbiting: the turn ratio alone"},
          {"fraction", c.fraction},
          {"orbiting", c.orbiting},
          {"mean_turn_ratio", c.mean_turn_ratio},
          {"revolutions", c.revolutions},
          {"bodies", c.bodies}};
}

}  // namespace millsim::measure
