// The two measurands that see how rolling is braked at low relative spin
// (docs/measurands.md, carried and gyro_off_axis): hand-made series with answers
// known in closed form, and the diagnosis's feature names for them and for the
// gyro's bias check (tests/test_gyro_accel_bias.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "diagnose/features.hpp"
#include "measure/carried.hpp"
#include "measure/gyro_off_axis.hpp"

namespace millsim::measure {
namespace {

constexpr double kTau = 1 / 30.0;

// R = 0.3 m at 75 % critical: omega = 0.75 sqrt(9.81 / 0.3) = 4.2888 rad/s.
BodySeries mill_body() {
  BodySeries b;
  b.mass = 0.5;
  b.inertia = Vec3(0.002, 0.001, 0.002).asDiagonal();  // a disk, symmetric about body y
  b.mill_radius = 0.3;
  b.mill_speed_percent = 75;
  return b;
}

double omega_of(const BodySeries& b) { return b.mill_speed_percent / 100 * std::sqrt(9.81 / b.mill_radius); }

// n samples of a body turning about the axis at rate w on radius r, from angle a0.
void circle(BodySeries& b, int n, double r, double w, double a0 = 0) {
  for (int k = 0; k < n; ++k) {
    const double t = b.track.t.size() * kTau, a = a0 + w * (k * kTau);
    b.track.t.push_back(t);
    b.track.v.push_back(Vec3(r * std::sin(a), -r * std::cos(a), 0));
  }
}

TEST(Carried, RigidWithTheShellAtRestAndTheWindow) {
  BodySeries b = mill_body();
  const double om = omega_of(b);
  circle(b, 40, 0.25, om);  // rides with the shell
  const Carried c = carried(b, 0, 1e300);
  // Samples 3 .. 36 have both neighbours three away: 34, all carried (the chord's
  // speed is omega r sin(3 omega tau)/(3 omega tau), 3 % short of the shell's, well inside 0.25 omega R).
  EXPECT_EQ(c.samples, 34u);
  EXPECT_DOUBLE_EQ(c.fraction, 1.0);

  BodySeries rest = mill_body();
  for (int k = 0; k < 20; ++k) {
    rest.track.t.push_back(k * kTau);
    rest.track.v.push_back(Vec3(0.1, -0.2, 0));  // still, where the shell's motion is omega * 0.224 m = 0.75 omega R
  }
  EXPECT_DOUBLE_EQ(carried(rest, 0, 1e300).fraction, 0.0);
  // A window that holds samples 0 .. 9 only: samples 3 .. 6.
  EXPECT_EQ(carried(rest, 0, 9 * kTau + 1e-9).samples, 4u);
  EXPECT_TRUE(std::isnan(carried(rest, 100, 200).fraction));
}

TEST(Carried, ThresholdIsAQuarterOfTheShellSpeed) {
  // On r = 0.6 R a body turning at omega' slips against the shell by |omega' - omega| r
  // times the chord factor sin(3 w tau) / (3 w tau), and is carried while that is below
  // 0.25 omega R: |omega' - omega| < 0.25 / 0.6 omega, up to the chord's few per cent.
  for (const double rel : {0.30, 0.38, 0.46, 0.54}) {
    BodySeries b = mill_body();
    const double om = omega_of(b);
    circle(b, 20, 0.6 * b.mill_radius, om * (1 - rel));
    const double w = om * (1 - rel), h = 3 * kTau;
    // The central difference over +-h of a circle: the chord, |dx| / 2h = 2 r sin(w h) / 2h, along the tangent.
    const double slip = 0.6 * b.mill_radius * std::abs(std::sin(w * h) / h - om);
    const bool expect = slip < 0.25 * om * b.mill_radius;
    EXPECT_DOUBLE_EQ(carried(b, 0, 1e300).fraction, expect ? 1.0 : 0.0) << "rel " << rel << " slip " << slip;
  }
  // Both sides of the line occur among the four.
  BodySeries lo = mill_body(), hi = mill_body();
  circle(lo, 20, 0.18, omega_of(lo) * 0.62);
  circle(hi, 20, 0.18, omega_of(hi) * 0.54);
  EXPECT_DOUBLE_EQ(carried(lo, 0, 1e300).fraction, 1.0);
  EXPECT_DOUBLE_EQ(carried(hi, 0, 1e300).fraction, 0.0);
}

TEST(GyroOffAxis, RmsAcrossTheSymmetryAxis) {
  BodySeries b = mill_body();
  // w = (A cos phi, S, A sin phi): w_x^2 + w_z^2 = A^2 at every sample, whatever the spin S.
  const double A = 0.7;
  for (int k = 0; k < 1000; ++k) {
    const double phi = 0.37 * k, t = k * 1e-3;
    b.gyro.t.push_back(t);
    b.gyro.v.push_back(Vec3(A * std::cos(phi), 3.0 + std::sin(0.1 * k), A * std::sin(phi)));
  }
  const GyroOffAxis o = gyro_off_axis(b, 0, 1e300);
  ASSERT_TRUE(o.axis.has_value());
  EXPECT_EQ(*o.axis, 1);
  EXPECT_EQ(o.samples, 1000u);
  EXPECT_NEAR(o.rms, A, 1e-12);
  // Half the record at A, half at 0 (the window's second half): rms = A / sqrt(2).
  for (int k = 500; k < 1000; ++k) b.gyro.v[k] = Vec3(0, 2.0, 0);
  EXPECT_NEAR(gyro_off_axis(b, 0, 1e300).rms, A / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(gyro_off_axis(b, 0.5, 1e300).rms, 0.0, 1e-12);
  const nlohmann::json j = to_json(o);
  EXPECT_EQ(j["symmetry_axis"].get<int>(), 1);
  EXPECT_NEAR(j["rms_rad_s"].get<double>(), A, 1e-12);
}

TEST(GyroOffAxis, NoAxisForASphereOrThreeDistinctMoments) {
  BodySeries s = mill_body();
  s.inertia = Vec3(0.001, 0.001, 0.001).asDiagonal();
  s.gyro.t = {0, 1};
  s.gyro.v = {Vec3(1, 2, 3), Vec3(3, 2, 1)};
  const GyroOffAxis o = gyro_off_axis(s, 0, 1e300);
  EXPECT_FALSE(o.axis.has_value());
  EXPECT_TRUE(std::isnan(o.rms));
  EXPECT_TRUE(to_json(o).contains("error"));
  s.inertia = Vec3(0.001, 0.002, 0.003).asDiagonal();
  EXPECT_FALSE(gyro_off_axis(s, 0, 1e300).axis.has_value());
  // Within 2 % counts as equal: a tabled inertia's rounding does not lose the axis.
  s.inertia = Vec3(0.001738, 0.001114, 0.001741).asDiagonal();
  ASSERT_TRUE(gyro_off_axis(s, 0, 1e300).axis.has_value());
  EXPECT_EQ(*gyro_off_axis(s, 0, 1e300).axis, 1);
}

TEST(RollingMeasurands, AreDiagnosisFeatures) {
  nlohmann::json m = {{"carried", {{"fraction", 0.0125}}}, {"gyro_off_axis", {{"rms_rad_s", 1.18}}}};
  const auto f = diagnose::feature_map(m);
  ASSERT_TRUE(f.count("track.carried_fraction"));
  ASSERT_TRUE(f.count("gyro.off_axis_rms"));
  EXPECT_DOUBLE_EQ(f.at("track.carried_fraction"), 0.0125);
  EXPECT_DOUBLE_EQ(f.at("gyro.off_axis_rms"), 1.18);
  m["gyro_accel_bias"] = {{"bias_rad_s", {nullptr, 0.31, -0.02}}};
  const auto fb = diagnose::feature_map(m);
  EXPECT_FALSE(fb.count("gyro.accel_bias_x"));
  EXPECT_DOUBLE_EQ(fb.at("gyro.accel_bias_y"), 0.31);
  EXPECT_DOUBLE_EQ(fb.at("gyro.accel_bias_z"), -0.02);
  // A sphere's section has no rms: no feature, so a 3D library simply lacks it.
  m["gyro_off_axis"] = {{"error", "no axis"}};
  EXPECT_FALSE(diagnose::feature_map(m).count("gyro.off_axis_rms"));
}

}  // namespace
}  // namespace millsim::measure
