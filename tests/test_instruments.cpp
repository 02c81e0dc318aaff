// Virtual instruments: the gyro reads body-frame angular velocity with the
// thesis's noise and saturation, the accelerometers read specific force
// (gravity included, centripetal terms at their offsets), the thermal model
// takes its share of the heat its contacts dissipate, the camera the position.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "instruments/instrument_bank.hpp"

namespace millsim::test {
namespace {

struct Recorder final : InstrumentSink {
  std::vector<Vec3> gyro_clean, gyro_meas, acc_clean[2];
  std::vector<double> t_gyro, temp, heat, cam_x, cam_y;
  void gyro(int, double t, const Vec3& c, const Vec3& m) override {
    t_gyro.push_back(t);
    gyro_clean.push_back(c);
    gyro_meas.push_back(m);
  }
  void accel(int, double, const Vec3 c[2], const Vec3[2]) override {
    acc_clean[0].push_back(c[0]);
    acc_clean[1].push_back(c[1]);
  }
  void temperature(int, double, double k, double q) override {
    temp.push_back(k);
    heat.push_back(q);
  }
  void camera(int, double, double x, double y) override {
    cam_x.push_back(x);
    cam_y.push_back(y);
  }
};

MillModel instrumented(ModelSpec spec, InstrumentSpec inst) {
  MillModel m = make_model(spec);
  m.instruments = {inst};
  return m;
}

TEST(Instruments, GyroReadsBodyFrameRateWithTheThesisNoiseAndSaturation) {
  ModelSpec spec;
  BodyModel b = sphere(0.05, 1.17);
  b.inertia << 0.001377, 0.000003, 0.000001, 0.000003, 0.001377, -0.000001, 0.000001, -0.000001, 0.001387;
  spec.bodies = {b};
  spec.gravity = Vec3::Zero();
  spec.pair = pair(1e4, 0.4, 0.35);
  InstrumentSpec inst;
  inst.body = 0;
  inst.gyro = GyroSpec{};
  inst.camera = CameraSpec{};
  const MillModel m = instrumented(spec, inst);
  for (double w : {2.0, 10.0}) {
    MillState s = state_at(m, {Vec3(0.1, 0.2, 0.3)});
    s.time = 0;
    s.w[0] = Vec3(0.3, -0.2, w);
    s.v[0] = Vec3(0.5, 0, 0);
    Workspace ws(m);
    InstrumentBank bank(m);
    Recorder r;
    for (int k = 0; k < 20000; ++k) {
      bank.step(m, s, ws, k, r);
      step(m, s, ws);
    }
    ASSERT_GT(r.gyro_clean.size(), 100u);
    EXPECT_NEAR(r.t_gyro[1] - r.t_gyro[0], 1e-3, 1e-3 * 0.05);  // 1 kHz
    // Clean: the body-frame rate, so |omega| is kept however the body turns.
    for (const Vec3& c : r.gyro_clean) EXPECT_NEAR(c.norm(), Vec3(0.3, -0.2, w).norm(), 1e-3);
    double s2 = 0, maxabs = 0;
    for (std::size_t k = 0; k < r.gyro_clean.size(); ++k) {
      const Vec3 d = r.gyro_meas[k] - r.gyro_clean[k];
      if (w < 5) s2 += d.squaredNorm();
      maxabs = std::max(maxabs, r.gyro_meas[k].cwiseAbs().maxCoeff());
    }
    if (w < 5) {
      EXPECT_NEAR(std::sqrt(s2 / (3.0 * r.gyro_clean.size())), 0.0989, 0.0989 * 0.05);
    } else {
      EXPECT_LE(maxabs, 5.23);
      EXPECT_GE(maxabs, 5.23 - 1e-12);  // saturated
    }
    ASSERT_GE(r.cam_x.size(), 10u);  // 30 Hz over 0.4 s
    EXPECT_NEAR(r.cam_x[0], 0.1, 1e-12);
    EXPECT_NEAR(r.cam_y[0], 0.2, 1e-12);
  }
}

TEST(Instruments, AccelerometersReadSpecificForceAtTheirOffsets) {
  // A ball resting on a floor reads +g upward; spinning about its vertical axis
  // at w, a sensor 25 mm off the axis adds the centripetal -w^2 r.
  ModelSpec spec;
  spec.bodies = {sphere(0.05, 1.17)};
  spec.parts = {floor_mesh(1.0)};
  spec.pair = pair(1e5, 0.7, 0.0);  // frictionless: the spin about y persists
  InstrumentSpec inst;
  inst.body = 0;
  inst.accel = AccelSpec{};
  const MillModel m = instrumented(spec, inst);
  MillState s = state_at(m, {Vec3(0, 0.05 - 1.17 * 9.81 / 1e5, 0)});
  s.time = 0;
  const double w = 4.0;
  s.w[0] = Vec3(0, w, 0);
  Workspace ws(m);
  InstrumentBank bank(m);
  Recorder r;
  for (int k = 0; k < 30000; ++k) {
    step(m, s, ws);
    bank.step(m, s, ws, k, r);
  }
  ASSERT_FALSE(r.acc_clean[0].empty());
  // Body frame = world frame rotated about y; compare magnitudes of the parts.
  const Vec3 f = r.acc_clean[0].back();
  EXPECT_NEAR(std::abs(f.y()), 9.81, 0.01 * 9.81) << "gravity's absence: the floor's push";
  EXPECT_NEAR(std::hypot(f.x(), f.z()), w * w * 0.025, 0.02 * w * w * 0.025) << "centripetal at 25 mm";
  const Vec3 g = r.acc_clean[1].back();
  EXPECT_NEAR((f + g).norm() / 2, 9.81, 0.01 * 9.81) << "the two sensors' centripetal parts cancel";
}

class ThermalShare : public ::testing::TestWithParam<std::string> {};

TEST_P(ThermalShare, HeatInIsTheShareOfEveryBookAtItsContacts) {
  // A ball dropped onto a floor while moving sideways (it bounces, slides, rolls):
  // the heat it takes in equals share x every book of its contacts (here all of
  // them), the torque model's line included, and its temperature rises by Q / C.
  ModelSpec spec;
  spec.bodies = {sphere(0.05, 1.17)};
  spec.parts = {floor_mesh(3.0)};
  spec.pair = pair(1e4, 0.4, 0.3);
  spec.law.torque = GetParam();
  spec.alpha = 0.5;
  InstrumentSpec inst;
  inst.body = 0;
  ThermalSpec th;
  th.loss = 0;
  th.share = 0.5;
  th.rate = 1e5;  // every step, so the last sample is the last step
  inst.thermal = th;
  const MillModel m = instrumented(spec, inst);
  MillState s = state_at(m, {Vec3(0, 0.3, 0)});
  s.time = 0;
  s.v[0] = Vec3(0.5, 0, 0);
  s.w[0] = Vec3(0, 0, 20.0);  // spinning against the slide, so the torque model matters
  Workspace ws(m);
  InstrumentBank bank(m);
  Recorder r;
  for (int k = 0; k < 3000; ++k) {
    step(m, s, ws);
    bank.step(m, s, ws, k + 1, r);
  }
  const EnergyLedger& e = s.energy;
  const double books = e.dissipated() + e.diss_torque;
  ASSERT_GT(books, 1.0);
  ASSERT_GT(e.diss_t, 0.1);
  if (GetParam() == "scaled") {
    ASSERT_GT(std::abs(e.diss_torque), 0.01) << "the torque line must be in play";
  }
  EXPECT_NEAR(r.heat.back(), 0.5 * books, 1e-9 * books);
  EXPECT_NEAR(r.temp.back() - th.ambient, r.heat.back() / th.heat_capacity, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(TorqueModels, ThermalShare, ::testing::Values("standard", "scaled"));

}  // namespace
}  // namespace millsim::test
