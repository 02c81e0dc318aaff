// Planar (2D) mode, simulation.planar = true: bodies stay in their x-y plane and turn
// about z only (docs/equations.md, Planar mode).
//  - a disk rolls down an incline at a = 2/3 g sin(theta) when tan(theta) < 3 mu
//    (solid disk, I = m r^2 / 2) and slides at g (sin - mu cos) otherwise;
//  - over a 10 s lab-2d run z, v_z, w_x and w_y stay exactly what they were, while the
//    same run free in 3D does move along z and tilt (so the check can fail);
//  - the energy balance closes as in 3D;
//  - a planar scene whose gravity leaves the plane is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "dynamics/energy.hpp"
#include "fixtures.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"

namespace millsim::test {
namespace {

TEST(Planar, DiskOnAnInclineRollsAtTwoThirdsGSinThetaOrSlides) {
  const double r = 0.0575, L = 0.092, mass = 0.4843, g = 9.81, mu = 0.35;  // rolls below tan = 1.05
  for (double deg : {10.0, 30.0, 40.0, 55.0, 70.0}) {
    const double th = deg * M_PI / 180;
    ModelSpec spec;
    spec.bodies = {cylinder(r, L, mass)};  // a disk lying along z
    spec.parts = {floor_mesh(2.0, 40)};
    spec.pair = pair(1e6, 0.3, mu);  // stiff: the lever arm stays r
    spec.gravity = Vec3(g * std::sin(th), -g * std::cos(th), 0);
    spec.planar = true;
    const MillModel m = make_model(spec);
    MillState s = state_at(m, {Vec3(-1.5, r - mass * g * std::cos(th) / 1e6, 0.3)});
    s.time = 0;
    Workspace ws(m);
    const double x0 = s.x[0].x(), T = 0.8;
    while (s.time < T) step(m, s, ws);
    const double a = 2 * (s.x[0].x() - x0) / (s.time * s.time);
    const bool rolls = std::tan(th) < 3 * mu;
    const double expected = rolls ? 2.0 / 3.0 * g * std::sin(th) : g * (std::sin(th) - mu * std::cos(th));
    EXPECT_NEAR(a, expected, 0.02 * expected) << deg << " deg";
    if (rolls) {
      EXPECT_NEAR(-s.w[0].z() * r, s.v[0].x(), 0.01 * s.v[0].x()) << deg << " deg: rolling without slip";
    }
    EXPECT_EQ(s.x[0].z(), 0.3) << deg << " deg";
  }
}

// Worst departures from the plane and of the balance at every output sample.
struct PlaneWatch final : RunObserver {
  std::vector<double> z0;
  double dz = 0, vz = 0, wxy = 0, tilt = 0, wz_max = 0, balance = 0, work_in = 0;
  void on_output(const MillModel& m, const MillState& s, const IntervalMeans&) override {
    if (z0.empty())
      for (const Vec3& x : s.x) z0.push_back(x.z());
    for (int i = 0; i < m.body_count(); ++i) {
      dz = std::max(dz, std::abs(s.x[i].z() - z0[i]));
      vz = std::max(vz, std::abs(s.v[i].z()));
      wxy = std::max(wxy, std::hypot(s.w[i].x(), s.w[i].y()));
      wz_max = std::max(wz_max, std::abs(s.w[i].z()));
      const Vec3 axis = s.q[i] * (m.bodies[i].R_bp.transpose() * Vec3::UnitY());
      tilt = std::max(tilt, 1 - std::abs(axis.z()));
    }
    balance = std::max(balance, std::abs(balance_error(m, s)));
    work_in = s.energy.work_in;
  }
  void on_instrumented(const MillModel&, const MillState&) override {}
};

PlaneWatch run_watched(const std::string& scene, const std::vector<std::string>& sets) {
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/" + scene, sets);
  MillState s = initial_state(m);
  Workspace ws(m);
  PlaneWatch w;
  run_simulation(m, s, ws, &w, RunControl{});
  return w;
}

TEST(Planar, TenSecondsOfLab2dStayInThePlaneAndBalance) {
  const std::vector<std::string> sets = {"simulation.duration=10", "simulation.settle_time=0.5"};
  for (const std::string scene : {"lab-2d-planar.toml", "lab-2d.toml"}) {
    std::vector<std::string> s = sets;
    if (scene == "lab-2d.toml") s.push_back("simulation.planar=true");  // with its end walls
    const PlaneWatch w = run_watched(scene, s);
    EXPECT_EQ(w.dz, 0.0) << scene << ": m, largest change of z";
    EXPECT_EQ(w.vz, 0.0) << scene;
    EXPECT_EQ(w.wxy, 0.0) << scene;
    EXPECT_LT(w.tilt, 1e-12) << scene << ": cylinder axes stay along z";
    EXPECT_GT(w.wz_max, 2.0) << scene << ": rad/s, the charge must really tumble";
    ASSERT_GT(w.work_in, 1.0) << scene;
    EXPECT_LT(w.balance, 1e-3 * w.work_in) << scene << ": J, worst balance error; work_in " << w.work_in;
  }
  // The same charge free in 3D leaves the plane: the checks above can fail.
  const PlaneWatch free3d = run_watched("lab-2d.toml", sets);
  EXPECT_GT(free3d.dz, 1e-4);
  EXPECT_GT(free3d.wxy, 1e-3);
}

TEST(Planar, GravityOutOfThePlaneIsRefused) {
  const std::string scene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d-planar.toml";
  try {
    load_scene(scene, {"simulation.gravity=[0.0, -9.81, 0.5]"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.planar"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scene(scene, {"simulation.planar=2"}), InputError);
}

}  // namespace
}  // namespace millsim::test
