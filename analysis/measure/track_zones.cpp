#include "measure/track_zones.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "stats/distributions.hpp"

namespace millsim::measure {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The samples E_k uses (measurands.cpp): both ends of the forward difference in the
// window, so the zones and E_k describe the same instants.
void for_each_difference(const BodySeries& b, double from, double to,
                         const std::function<void(const Vec3& x, const Vec3& v)>& f) {
  const auto& tr = b.track;
  auto in = [&](double t) { return t >= from && t <= to; };
  for (std::size_t k = 0; k + 1 < tr.t.size(); ++k) {
    if (!in(tr.t[k]) || !in(tr.t[k + 1])) continue;
    f(tr.v[k], (tr.v[k + 1] - tr.v[k]) / (tr.t[k + 1] - tr.t[k]));
  }
}

}  // namespace

double polar_angle_deg(double x, double y) { return std::atan2(x, -y) * 180 / M_PI; }

TrackZones track_zones(const BodySeries& b, double from, double to, double g) {
  const double R = b.mill_radius;
  const double omega = b.mill_speed_percent / 100.0 * std::sqrt(g / R);
  const double vt_cascade = zone_rule::kCascadeVt * omega * R;
  std::size_t n = 0, cascade = 0, shoulder = 0, toe = 0, bed = 0;
  for_each_difference(b, from, to, [&](const Vec3& x, const Vec3& v) {
    ++n;
    const double theta = polar_angle_deg(x.x(), x.y());
    const double r = std::hypot(x.x(), x.y());
    // The shell's direction of motion at the body: z x r / |r| (the axis itself: +x).
    const double tx = r > 0 ? -x.y() / r : 1.0, ty = r > 0 ? x.x() / r : 0.0;
    if (v.x() * tx + v.y() * ty < vt_cascade)
      ++cascade;
    else if (theta >= zone_rule::kShoulderDeg)
      ++shoulder;
    else if (theta < zone_rule::kToeDeg)
      ++toe;
    else
      ++bed;
  });
  TrackZones z;
  z.samples = n;
  auto frac = [&](std::size_t c) { return n ? static_cast<double>(c) / n : kNaN; };
  z.cascade = frac(cascade);
  z.shoulder = frac(shoulder);
  z.toe = frac(toe);
  z.bed = frac(bed);
  return z;
}

TrackProfile track_profile(const BodySeries& b, double from, double to) {
  const double r_rim = zone_rule::kRimRadius * b.mill_radius;
  TrackProfile p;
  double sx = 0, sy = 0;
  std::vector<double> rim, radius;
  for_each_difference(b, from, to, [&](const Vec3& x, const Vec3&) {
    ++p.samples;
    sx += x.x();
    sy += x.y();
    const double r = std::hypot(x.x(), x.y());
    radius.push_back(r);
    if (r >= r_rim) rim.push_back(polar_angle_deg(x.x(), x.y()));
  });
  p.x_mean = p.samples ? sx / p.samples : kNaN;
  p.y_mean = p.samples ? sy / p.samples : kNaN;
  p.rim_samples = rim.size();
  p.r_outer = radius.empty() ? kNaN : stats::quantile(std::move(radius), zone_rule::kOuterRadiusQuantile);
  if (!rim.empty()) {
    std::sort(rim.begin(), rim.end());
    p.toe_deg = stats::quantile_sorted(rim, zone_rule::kToeQuantile);
    p.shoulder_deg = stats::quantile_sorted(rim, zone_rule::kShoulderQuantile);
  }
  return p;
}

nlohmann::json to_json(const TrackZones& z) {
  char def[400];
  std::snprintf(def, sizeof def,
                "per track sample k with v = (x_{k+1} - x_k) / tau in the window, theta = atan2(x, -y) in degrees "
                "(0 at the lowest shell point, + towards +x), omega = (N/100) sqrt(g/R), t = z x r/|r|: cascade if v . t < %g omega R; "
                "else shoulder if theta >= %g; else toe if theta < %g; else bed",
                zone_rule::kCascadeVt, zone_rule::kShoulderDeg, zone_rule::kToeDeg);
  return {{"definition", def},
          {"samples", z.samples},
          {"fractions", {{"cascade", z.cascade}, {"shoulder", z.shoulder}, {"toe", z.toe}, {"bed", z.bed}}}};
}

nlohmann::json to_json(const TrackProfile& p) {
  char def[400];
  std::snprintf(def, sizeof def,
                "theta = atan2(x, -y) in degrees over the zones' track samples with r >= %g R: toe_deg its %gth "
                "percentile, shoulder_deg its %gth (type 7); x_mean_m, y_mean_m the centroid of all the samples; "
                "r_outer_m the %gth percentile of r = |(x, y)| over all the samples",
                zone_rule::kRimRadius, 100 * zone_rule::kToeQuantile, 100 * zone_rule::kShoulderQuantile,
                100 * zone_rule::kOuterRadiusQuantile);
  nlohmann::json j = {{"definition", def},
                      {"samples", p.samples},
                      {"rim_samples", p.rim_samples},
                      {"x_mean_m", p.x_mean},
                      {"y_mean_m", p.y_mean},
                      {"r_outer_m", p.r_outer}};
  j["toe_deg"] = p.toe_deg ? nlohmann::json(*p.toe_deg) : nlohmann::json(nullptr);
  j["shoulder_deg"] = p.shoulder_deg ? nlohmann::json(*p.shoulder_deg) : nlohmann::json(nullptr);
  return j;
}

}  // namespace millsim::measure
