#include "measure/carried.hpp"

#include <cmath>

namespace millsim::measure {

Carried carried(const BodySeries& b, double from, double to, double g) {
  const double R = b.mill_radius;
  const double omega = b.mill_speed_percent / 100.0 * std::sqrt(g / R);
  const double limit = carried_rule::kSlip * omega * R;
  const auto& tr = b.track;
  const std::size_t h = carried_rule::kHalfSpan;
  Carried c;
  std::size_t hit = 0;
  auto in = [&](double t) { return t >= from && t <= to; };
  for (std::size_t k = h; k + h < tr.t.size(); ++k) {
    if (!in(tr.t[k - h]) || !in(tr.t[k + h])) continue;
    ++c.samples;
    const Vec3& x = tr.v[k];
    const double span = tr.t[k + h] - tr.t[k - h];
    const double vx = (tr.v[k + h].x() - tr.v[k - h].x()) / span - (-omega * x.y());
    const double vy = (tr.v[k + h].y() - tr.v[k - h].y()) / span - omega * x.x();
    hit += std::hypot(vx, vy) < limit;
  }
  c.fraction = c.samples ? static_cast<double>(hit) / c.samples : std::nan("");
  return c;
}

nlohmann::json to_json(const Carried& c) {
  return {{"samples", c.samples},
          {"fraction", std::isfinite(c.fraction) ? nlohmann::json(c.fraction) : nlohmann::json(nullptr)},
          {"rule",
           "velocity over +-3 track samples; carried if |v - omega z x r| < 0.25 omega R, "
           "omega = (N/100) sqrt(g/R) (docs/measurands.md, Carried with the shell)"}};
}

}  // namespace millsim::measure
