#pragma once
// Where in the mill's cross-section the instrumented body spends its time, from its
// camera track alone, so a run and a lab recording are read by the same rule
// (docs/measurands.md, Zones and track profile).
#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"

namespace millsim::measure {

// The zone rule's thresholds, all in one place.
namespace zone_rule {
// The bed moves with the shell: at the body's place the shell's rigid rotation goes
// along t = z x r/|r| (+x at the bottom) at omega |r|. A body moving against that
// direction faster than a quarter of the shell speed, v . t < -0.25 omega R, is in the
// free-surface flow (cascade or cataract). Along t rather than along x, so a body
// carried up by a lifter (v along +t) is never counted as cascade; a quarter keeps the
// track's noise and the slow slip of the bed against the shell out of it.
inline constexpr double kCascadeVt = -0.25;  // times omega R, along the shell's direction of motion
// Beyond 45 degrees up the rising side the charge is lifted more than it is carried
// along the bottom: the shoulder. Below -15 degrees, on the falling side, is where
// the cascade lands: the toe. In between, the bulk carried with the shell: the bed.
inline constexpr double kShoulderDeg = 45;
inline constexpr double kToeDeg = -15;
// track_profile's toe and shoulder: only samples near the shell say where the charge
// meets it; 0.6 R keeps the body's passes through the mill's middle (in flight, in
// the cascade) out without needing its diameter, which a lab track does not give.
inline constexpr double kRimRadius = 0.6;  // times R
// Percentiles rather than the extremes: a single far sample (a cataracting throw, a
// tracker outlier) does not move them.
inline constexpr double kToeQuantile = 0.05, kShoulderQuantile = 0.95;
// The track's outer radius: a body lying on the shell between lifters has its centre
// at R minus its own radius (plus the contact's overlap), and that is where the track
// spends its outermost percent, so this percentile sees the body's size. The 99th: on
// lab-2d a disk can ride a layer in (0.1 m further in) for most of a minute and
// touch the shell for 2 % of it, which takes the 95th down to that layer (2 base seeds
// of 30 at 60 s) but not the 99th; and not the largest, which one throw against the
// shell or a tracker outlier sets.
inline constexpr double kOuterRadiusQuantile = 0.99;
}  // namespace zone_rule

struct TrackZones {
  std::size_t samples = 0;                      // track samples with a forward difference in the window
  double cascade = 0, shoulder = 0, toe = 0, bed = 0;  // fractions of samples (NaN with no samples)
};

struct TrackProfile {
  std::size_t samples = 0, rim_samples = 0;     // all, and those with r >= kRimRadius R
  std::optional<double> toe_deg, shoulder_deg;  // none without rim samples
  double x_mean = 0, y_mean = 0;                // m, centroid of the samples (NaN with none)
  double r_outer = 0;                           // m, kOuterRadiusQuantile of |x| over the samples (NaN with none)
};

// Both use the track samples k with t_k and t_{k+1} in [from, to], the samples E_k
// has (Eq. 3.1): the position is x_k, the velocity (x_{k+1} - x_k) / (t_{k+1} - t_k).
// omega = (mill_speed_percent / 100) sqrt(g / R).
TrackZones track_zones(const BodySeries& b, double from, double to, double g = 9.81);
TrackProfile track_profile(const BodySeries& b, double from, double to);

// theta in degrees: from the lowest point of the shell, positive towards +x.
double polar_angle_deg(double x, double y);

nlohmann::json to_json(const TrackZones& z);
nlohmann::json to_json(const TrackProfile& p);

}  // namespace millsim::measure
