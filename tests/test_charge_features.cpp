// Whole-charge sections of `measure` (docs/measurands.md): charge_energy and centrifuging,
// on charges whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "measure/centrifuging.hpp"
#include "measure/charge_energy.hpp"

namespace millsim::measure {
namespace {

constexpr double kR = 0.762, kG = 9.81;

// n bodies, T samples 0.01 s apart; pose(k, i) fills position, velocity and spin.
template <class F>
ChargeSeries series(std::size_t n, std::size_t T, double omega, F pose) {
  ChargeSeries c;
  c.source = "synthetic";
  c.n = n;
  c.mill_radius = kR;
  c.gravity_y = -kG;
  c.mass.assign(n, 2.0);
  c.radius.assign(n, 0.05);
  c.instrumented.assign(n, 0.0);
  c.inertia.assign(n, Mat3::Identity() * (0.4 * 2.0 * 0.05 * 0.05));
  for (std::size_t k = 0; k < T; ++k) {
    const double t = 0.01 * k;
    c.t.push_back(t);
    c.mill_t.push_back(t);
    c.mill_angle.push_back(omega * t);
    c.mill_omega.push_back(omega);
    c.mill_torque.push_back(10.0);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 x, v, w;
      pose(t, i, x, v, w);
      for (int d = 0; d < 3; ++d) {
        c.x.push_back(x[d]);
        c.v.push_back(v[d]);
        c.w.push_back(w[d]);
      }
      for (double qv : {1.0, 0.0, 0.0, 0.0}) c.q.push_back(qv);
    }
  }
  return c;
}

TEST(ChargeFeatures, RigidlyTurningChargeCentrifugesAndTumblingOneDoesNot) {
  const double omega = 3.0, r = 0.7;  // 4.3 revolutions in 9 s
  // Bodies 0-4 ride on the shell, 5-9 swing +-60 deg about the bottom (a tumbling bed), and
  // 10-11 go round the axis on a circle through the mill's middle, once per mill turn (fliers
  // thrown over the axis): they orbit but do not centrifuge.
  const ChargeSeries c = series(12, 900, omega, [&](double t, std::size_t i, Vec3& x, Vec3& v, Vec3& w) {
    if (i >= 10) {
      const double a = omega * t + i;  // a circle of radius 0.35 centred 0.3 m off the axis
      x = Vec3(0.3 + 0.35 * std::cos(a), 0.35 * std::sin(a), 0.05);
    } else {
      const double a = i < 5 ? omega * t + 0.6 * i : -M_PI / 2 + (M_PI / 3) * std::sin(2.1 * t + i);
      x = Vec3(r * std::cos(a), r * std::sin(a), 0.05);
    }
    v = Vec3::Zero();
    w = Vec3::Zero();
  });
  const Centrifuging f = centrifuging(c, 0.0, 9.0);
  EXPECT_EQ(f.bodies, 12);
  EXPECT_DOUBLE_EQ(f.fraction, 5.0 / 12.0);
  EXPECT_DOUBLE_EQ(f.orbiting, 7.0 / 12.0);
  EXPECT_NEAR(f.mean_turn_ratio, 7.0 / 12.0, 0.03);  // the swingers gain a fraction of a turn at most
  EXPECT_NEAR(f.revolutions, omega * 8.99 / (2 * M_PI), 1e-9);
  EXPECT_THROW(centrifuging(c, 0.0, 1.0), InputError) << "under one revolution";
}

TEST(ChargeFeatures, EnergyPerKgOfAKnownCharge) {
  // Body i sits at height y_i = -R + 0.1 i, moves at 0.5 m/s and spins at 4 rad/s about z.
  const ChargeSeries c = series(8, 50, 1.0, [&](double, std::size_t i, Vec3& x, Vec3& v, Vec3& w) {
    x = Vec3(0.0, -kR + 0.1 * i, 0.05);
    v = Vec3(0.3, 0.4, 0.0);
    w = Vec3(0, 0, 4.0);
  });
  const ChargeEnergy e = charge_energy(c, 0.0, 1.0);
  EXPECT_EQ(e.bodies, 8);
  EXPECT_EQ(e.samples, 50);
  // e_p = g y': the mean of 0, 0.1, ..., 0.7 is 0.35 m; sd of those heights is sqrt(0.06) 0.1.
  EXPECT_NEAR(e.e_p.mean, kG * 0.35, 1e-12);
  double ss = 0;
  for (int i = 0; i < 8; ++i) ss += std::pow(0.1 * i - 0.35, 2);
  EXPECT_NEAR(e.e_p.sd, kG * std::sqrt(ss * 50 / (8 * 50 - 1)), 1e-9);
  EXPECT_NEAR(e.e_k.mean, 0.125, 1e-12);
  EXPECT_NEAR(e.e_r.mean, 0.5 * 16 * 0.4 * 0.05 * 0.05, 1e-12);  // w^2 I / (2m), I = 2/5 m r^2
  EXPECT_NEAR(e.e.mean, kG * 0.35 + 0.125, 1e-12);
  EXPECT_NEAR(e.power_W_per_kg, 10.0 * 1.0 / 16.0, 1e-12);       // torque x omega / (8 x 2 kg)
  // A constant e_k has no spread, so no entropy (null in the JSON) rather than a number.
  EXPECT_TRUE(std::isnan(e.e_k.entropy));
  EXPECT_TRUE(std::isfinite(e.e_p.entropy));
}

}  // namespace
}  // namespace millsim::measure
