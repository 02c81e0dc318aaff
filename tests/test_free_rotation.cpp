// Torque-free rotation on the Bullet world, against closed forms:
//  - the instrumented ball of Table 3-2 (inertia with off-diagonal terms) keeps its
//    kinetic energy and angular momentum over 2 s at the lab's time step;
//  - a strongly asymmetric body spun near its intermediate axis flips with the period
//    of the Euler equations' elliptic solution (Landau & Lifshitz, Mechanics, sec. 37):
//      T = 4 K(k) / lambda,  lambda^2 = (I3 - I2)(M^2 - 2E I1) / (I1 I2 I3),
//      k^2 = (I2 - I1)(2E I3 - M^2) / ((I3 - I2)(M^2 - 2E I1))   when M^2 > 2E I2,
//    and I1, I3 exchanged when M^2 < 2E I2; the intermediate-axis rate changes sign
//    every T/2;
//    with the default splitting, energy and |L| stay put to 1e-8; Bullet's implicit
//    gyroscopic step (simulation.gyroscopic = "bullet") flips with the same period but
//    loses energy at first order in dt, the measured reason the splitting is kept;
//  - a sphere's spin is untouched (no gyroscopic term), to rounding.
#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <cmath>

#include "dynamics/energy.hpp"
#include "fixtures.hpp"

namespace millsim::test {
namespace {

MillModel free_body(const Mat3& inertia, double mass) {
  ModelSpec spec;
  BodyModel b = sphere(0.05, mass);
  b.inertia = inertia;
  spec.bodies = {b};
  spec.pair = pair(1.7e5, 0.3, 0.5);
  spec.gravity = Vec3::Zero();
  return make_model(spec);
}

Vec3 angular_momentum(const MillModel& m, const MillState& s) {
  const Vec3 wp = s.q[0].conjugate() * s.w[0];
  return s.q[0] * m.bodies[0].principal.cwiseProduct(wp);
}

TEST(FreeRotation, TheInstrumentedBallKeepsItsEnergyAndAngularMomentum) {
  Mat3 I;  // Table 3-2, kg m^2
  I << 0.001377, 0.000003, 0.000001, 0.000003, 0.001377, -0.000001, 0.000001, -0.000001, 0.001387;
  const MillModel m = free_body(I, 1.1708);
  ASSERT_LE(m.dt, 2e-5);
  MillState s = state_at(m, {Vec3(0, 0, 0)});
  s.w[0] = Vec3(3.0, -5.0, 7.0);  // rad/s, above the gyro's range on every axis
  Workspace ws(m);
  const double e0 = kinetic_rotational(m, s);
  const Vec3 l0 = angular_momentum(m, s);
  const std::int64_t n = std::llround(2.0 / m.dt);
  for (std::int64_t k = 0; k < n; ++k) step(m, s, ws);
  EXPECT_NEAR(kinetic_rotational(m, s) / e0, 1.0, 1e-9);
  EXPECT_LT((angular_momentum(m, s) - l0).norm() / l0.norm(), 1e-9);
  // The rate itself does move in the world (the body is not a sphere): the check can fail.
  EXPECT_GT((s.w[0] - Vec3(3.0, -5.0, 7.0)).norm(), 1e-3);
}

struct FlipRun {
  double period = 0, energy = 0, momentum = 0;  // analytic period; relative drifts at the end
  std::vector<double> flips;                   // times the intermediate-axis rate changed sign
};

FlipRun spin_near_the_intermediate_axis(GyroscopicStep how) {
  const double I1 = 2e-3, I2 = 3e-3, I3 = 4e-3;  // kg m^2, principal
  MillModel m = free_body(Vec3(I1, I2, I3).asDiagonal(), 1.0);
  m.gyroscopic = how;
  MillState s = state_at(m, {Vec3(0, 0, 0)});
  const Vec3 w0(0.2, 20.0, 0.0);  // rad/s, principal frame, near the intermediate axis
  s.w[0] = s.q[0] * w0;
  Workspace ws(m);

  FlipRun r;
  const double e2 = I1 * w0.x() * w0.x() + I2 * w0.y() * w0.y() + I3 * w0.z() * w0.z();  // 2E
  const double m2 = I1 * I1 * w0.x() * w0.x() + I2 * I2 * w0.y() * w0.y() + I3 * I3 * w0.z() * w0.z();
  double a = I1, c = I3;
  if (m2 < e2 * I2) std::swap(a, c);
  const double lambda = std::sqrt((c - I2) * (m2 - e2 * a) / (I1 * I2 * I3));
  const double k2 = (I2 - a) * (e2 * c - m2) / ((c - I2) * (m2 - e2 * a));
  EXPECT_GT(k2, 0.9);
  EXPECT_LT(k2, 1.0);
  r.period = 4 * boost::math::ellint_1(std::sqrt(k2)) / lambda;

  const double e0 = kinetic_rotational(m, s);
  const Vec3 l0 = angular_momentum(m, s);
  double prev = w0.y();
  while (s.time < 3.2 * r.period && r.flips.size() < 6) {
    step(m, s, ws);
    const double wy = (s.q[0].conjugate() * s.w[0]).y();
    if ((wy > 0) != (prev > 0)) r.flips.push_back(s.time);
    prev = wy;
  }
  r.energy = kinetic_rotational(m, s) / e0 - 1;
  r.momentum = (angular_momentum(m, s) - l0).norm() / l0.norm();
  return r;
}

TEST(FreeRotation, AnAsymmetricBodyFlipsWithTheEllipticPeriod) {
  for (GyroscopicStep how : {GyroscopicStep::Splitting, GyroscopicStep::BulletImplicit}) {
    const bool bullet = how == GyroscopicStep::BulletImplicit;
    const FlipRun r = spin_near_the_intermediate_axis(how);
    ASSERT_GE(r.flips.size(), 5u) << (bullet ? "bullet" : "splitting");
    for (std::size_t k = 1; k < r.flips.size(); ++k)
      EXPECT_NEAR(r.flips[k] - r.flips[k - 1], 0.5 * r.period, 1e-3 * r.period)
          << (bullet ? "bullet" : "splitting") << ", half-period " << k;
    if (!bullet) {
      EXPECT_LT(std::abs(r.energy), 1e-8);
      EXPECT_LT(r.momentum, 1e-8);
    } else {
      // What docs/bullet.md quotes: about -0.16 % of the energy in three flips at 20 rad/s.
      EXPECT_LT(r.energy, -1e-3);
      EXPECT_GT(r.energy, -3e-3);
    }
  }
}

TEST(FreeRotation, ASpheresSpinStaysPut) {
  const MillModel m = free_body(Vec3::Constant(1.1e-5).asDiagonal(), 0.0438);
  MillState s = state_at(m, {Vec3(0, 0, 0)});
  s.w[0] = Vec3(40.0, -25.0, 10.0);
  Workspace ws(m);
  for (int k = 0; k < 100000; ++k) step(m, s, ws);
  EXPECT_LT((s.w[0] - Vec3(40.0, -25.0, 10.0)).norm(), 1e-12);
  // The attitude turned about the fixed axis by |w| t.
  const double angle = Eigen::AngleAxisd(s.q[0]).angle();
  const double expected = std::remainder(Vec3(40.0, -25.0, 10.0).norm() * s.time, 2 * M_PI);
  EXPECT_NEAR(std::abs(std::remainder(angle, 2 * M_PI)), std::abs(expected), 1e-6);
}

}  // namespace
}  // namespace millsim::test
