// The gyro's bias from the accelerometer pair (docs/measurands.md, gyro_accel_bias):
// a spinning, rocking disk whose accelerometers read the rigid-body law exactly, so
// the bias across their baseline comes back to rounding; clipped samples and missing
// inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "measure/gyro_accel_bias.hpp"

namespace millsim::measure {
namespace {

// A disk spinning about body y with some rocking, accelerometers at +-0.03 m along x,
// read exactly by the rigid-body law; the gyro reads w + bias.
BodySeries spinning_disk(const Vec3& bias, double range = 0, double spin = 3, double swing = 2) {
  BodySeries b;
  b.mill_radius = 0.3;
  b.mill_speed_percent = 75;
  b.accel_offsets = std::array<Vec3, 2>{Vec3(0.03, 0, 0), Vec3(-0.03, 0, 0)};
  b.accel_1.emplace();
  b.accel_2.emplace();
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 1e-3;
    const Vec3 w(0.3 * std::sin(5 * t), spin + swing * std::sin(0.7 * t), 0.3 * std::cos(4 * t));
    const Vec3 alpha(1.5 * std::cos(5 * t), 0.7 * swing * std::cos(0.7 * t), -1.2 * std::sin(4 * t));
    const Vec3 common(0.5 * std::sin(t), 9.81 * std::cos(0.3 * t), 2.0);  // gravity and the centre's acceleration
    b.gyro.t.push_back(t);
    Vec3 g = w + bias;
    if (range > 0) g = g.cwiseMax(Vec3::Constant(-range)).cwiseMin(Vec3::Constant(range));
    b.gyro.v.push_back(g);
    for (int i = 0; i < 2; ++i) {
      const Vec3& r = (*b.accel_offsets)[i];
      TimeSeries3& a = i ? *b.accel_2 : *b.accel_1;
      a.t.push_back(t);
      a.v.push_back(common + alpha.cross(r) + w.cross(w.cross(r)));
    }
  }
  if (range > 0) b.gyro_range = range;
  return b;
}

TEST(GyroAccelBias, FindsTheBiasAcrossTheBaselineExactly) {
  // Along d (x) the pair sees no bias; across it (y, z) the fit is exact for exact data.
  const GyroAccelBias g = gyro_accel_bias(spinning_disk(Vec3(0.2, 0.4, -0.1)), 0, 1e300);
  ASSERT_TRUE(g.error.empty()) << g.error;
  EXPECT_NEAR(g.d_hat.x(), -1.0, 1e-15);
  EXPECT_NEAR(g.baseline, 0.06, 1e-9);
  EXPECT_DOUBLE_EQ(g.offsets_baseline, 0.06);
  EXPECT_FALSE(g.bias[0].has_value());
  ASSERT_TRUE(g.bias[1] && g.bias[2]);
  EXPECT_NEAR(*g.bias[1], 0.4, 1e-8);
  EXPECT_NEAR(*g.bias[2], -0.1, 1e-8);
  EXPECT_GT(g.samples, 19900u);  // all but the sensors' own largest readings
  // No bias reads as none.
  const GyroAccelBias z = gyro_accel_bias(spinning_disk(Vec3::Zero()), 0, 1e300);
  EXPECT_NEAR(*z.bias[1], 0.0, 1e-8);
  EXPECT_NEAR(*z.bias[2], 0.0, 1e-8);
}

TEST(GyroAccelBias, ClippedGyroSamplesAreLeftOut) {
  // The spin reaches 5.4 rad/s with the bias; at a 4.5 rad/s range a part of the record
  // clips, and those samples would read a spin too low for the pair's pull.
  const BodySeries b = spinning_disk(Vec3(0, 0.4, 0), 4.5);
  const GyroAccelBias g = gyro_accel_bias(b, 0, 1e300);
  ASSERT_TRUE(g.error.empty()) << g.error;
  EXPECT_LT(g.samples, 19000u);
  EXPECT_GT(g.samples, 10000u);
  EXPECT_NEAR(*g.bias[1], 0.4, 1e-8);
}

TEST(GyroAccelBias, TheGyrosNoiseIsNotReadAsABias) {
  // White noise of 0.5 rad/s on every gyro axis (five times lab-2d's) and 0.02 m/s^2 on
  // the accelerometers, with the gyro clipping at 5 rad/s. Least squares on the noisy
  // gyro gave -0.04 rad/s of bias where there is none on a lab-2d run; the neighbours'
  // instrument and the choice of samples by them leave what the noise averages to.
  // The spin swings through both signs, as a tumbling disk's does: over a narrow band
  // of spins the square and the spin itself are nearly collinear and the fit is loose.
  for (const double bias : {0.0, 0.4}) {
    BodySeries b = spinning_disk(Vec3(0, bias, 0), 0, 0.5, 4);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    for (auto& w : b.gyro.v) w = (w + 0.5 * Vec3(n(rng), n(rng), n(rng))).cwiseMax(Vec3::Constant(-5)).cwiseMin(Vec3::Constant(5));
    for (auto& a : b.accel_1->v) a += 0.02 * Vec3(n(rng), n(rng), n(rng));
    for (auto& a : b.accel_2->v) a += 0.02 * Vec3(n(rng), n(rng), n(rng));
    b.gyro_range = 5.0;
    const GyroAccelBias g = gyro_accel_bias(b, 0, 1e300);
    ASSERT_TRUE(g.error.empty()) << g.error;
    EXPECT_NEAR(*g.bias[1], bias, 0.03) << "samples " << g.samples;
    EXPECT_NEAR(g.baseline, 0.06, 0.002);
  }
}

TEST(GyroAccelBias, SaysWhyWithoutOffsetsOrSensors) {
  BodySeries b = spinning_disk(Vec3::Zero());
  b.accel_offsets.reset();
  EXPECT_NE(gyro_accel_bias(b, 0, 1e300).error.find("offsets"), std::string::npos);
  EXPECT_TRUE(to_json(gyro_accel_bias(b, 0, 1e300)).contains("error"));
  b.accel_1.reset();
  EXPECT_EQ(gyro_accel_bias(b, 0, 1e300).error, "no accelerometers");
  const GyroAccelBias few = gyro_accel_bias(spinning_disk(Vec3::Zero()), 0, 0.05);
  EXPECT_NE(few.error.find("fewer than 100"), std::string::npos);
}

}  // namespace
}  // namespace millsim::measure
