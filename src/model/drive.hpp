#pragma once
// The mill's prescribed rotation about +z: a linear spin-up ramp from rest to
// omega over ramp_time, starting at t = 0 (the end of settling).
#include <algorithm>

namespace millsim {

struct DriveModel {
  double omega = 0;      // rad/s, steady speed (positive: counter-clockwise seen from +z)
  double ramp_time = 0;  // s

  double omega_at(double t) const {
    if (t <= 0) return 0;
    if (ramp_time <= 0 || t >= ramp_time) return omega;
    return omega * t / ramp_time;
  }
  // Exact integral of omega_at, so the mesh pose never drifts from the speed law.
  double angle_at(double t) const {
    if (t <= 0) return 0;
    if (ramp_time <= 0) return omega * t;
    const double tr = std::min(t, ramp_time);
    return 0.5 * omega * tr * tr / ramp_time + omega * std::max(0.0, t - ramp_time);
  }
};

}  // namespace millsim
