// Claim 6: a single ball carried by a lifter with a perpendicular face, friction
// off, rides the shell over the top above the Rose critical speed sqrt(g/(R-r))
// (thesis Eq. 1.2); at 90 % of it, it leaves the shell where
// omega^2 (R - r) = g cos(phi), phi from the top, within 3 deg.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace millsim::test {
namespace {

constexpr double kR = 0.762, kr = 0.0253, kG = 9.81;

struct Ride {
  double release_deg = -1;        // angle from the top where the shell contact ended
  double min_contact_deg = 1e9;   // smallest angle from the top with shell contact
};

Ride ride(double fraction_of_rose) {
  const double omega = fraction_of_rose * std::sqrt(kG / (kR - kr));
  MillModel m = mill_model(0.3048, 1, 0.0, pair(1e6, 0.4, 0.0), omega);
  const double rho = kR - kr, th = 1.5 * M_PI + std::asin((kr + 1e-4) / rho);  // ahead of the bottom lifter
  MillState s = state_at(m, {Vec3(rho * std::cos(th), rho * std::sin(th), 0.15)});
  s.v[0] = Vec3(0, 0, omega).cross(s.x[0]);  // carried along with the mill
  Workspace ws(m);
  Ride r;
  bool had_shell = false;
  const double t_end = 2 * M_PI / omega;  // about one revolution
  while (s.time < t_end) {
    step(m, s, ws);
    const Vec3 radial = Vec3(s.x[0].x(), s.x[0].y(), 0).normalized();
    bool shell = false;
    for (const Contact& c : s.contacts) shell |= (c.b == -1 && c.normal.dot(-radial) > 0.95);
    const double phi = std::atan2(s.x[0].x(), s.x[0].y()) * 180 / M_PI;  // from the top, + on the lifted side
    if (shell) {
      had_shell = true;
      r.min_contact_deg = std::min(r.min_contact_deg, phi);
    }
    if (had_shell && !shell && phi > 0 && phi < 90 && r.release_deg < 0) r.release_deg = phi;
    if (phi < -60) break;  // well past the top
  }
  return r;
}

TEST(RoseSpeed, AboveTheRoseSpeedTheBallStaysOnTheShellOverTheTop) {
  const Ride r = ride(1.05);
  EXPECT_LT(r.release_deg, 0) << "left the shell at " << r.release_deg << " deg from the top";
  EXPECT_LT(r.min_contact_deg, -30.0) << "shell contact must continue past the top";
  RecordProperty("min_contact_deg", std::to_string(r.min_contact_deg));
}

TEST(RoseSpeed, AtNinetyPercentTheBallLeavesWhereCentripetalForceEqualsGravity) {
  const Ride r = ride(0.9);
  const double expected = std::acos(0.9 * 0.9) * 180 / M_PI;  // 35.9 deg
  EXPECT_NEAR(r.release_deg, expected, 3.0);
  RecordProperty("release_deg", std::to_string(r.release_deg));
}

}  // namespace
}  // namespace millsim::test
