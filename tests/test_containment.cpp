// Claim 8: no body leaves the mill during 20 s of lab-3d at 70 % critical, and
// none passes through a liner: every centre stays inside the shell radius less
// its own radius (with room for the soft contacts' overlap) and between the walls.
// The same holds for a charge of convex ore fragments (scenes/lab-3d-fragments.toml),
// measured on the hulls' vertices, not their bounding spheres.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/initial_state.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"

namespace millsim::test {
namespace {

struct Containment final : RunObserver {
  double worst_radial = -1e9, worst_axial = -1e9;  // m, > 0 means outside
  int samples = 0;
  void on_output(const MillModel& m, const MillState& s, const IntervalMeans&) override {
    ++samples;
    for (int i = 0; i < m.body_count(); ++i) {
      const BodyModel& b = m.bodies[i];
      const Vec3& x = s.x[i];
      if (b.shape == Shape::Hull) {
        const Mat3 R = (s.q[i] * Quat(b.R_bp.transpose())).toRotationMatrix();  // body frame -> world
        for (const Vec3& p : *b.hull) {
          const Vec3 v = x + R * p;
          worst_radial = std::max(worst_radial, std::hypot(v.x(), v.y()) - m.mill_radius);
          worst_axial = std::max(worst_axial, std::max(-v.z(), v.z() - m.mill_length));
        }
        continue;
      }
      const double r = b.radius;
      worst_radial = std::max(worst_radial, std::hypot(x.x(), x.y()) + r - m.mill_radius);
      worst_axial = std::max(worst_axial, std::max(r - x.z(), x.z() + r - m.mill_length));
    }
  }
  void on_instrumented(const MillModel&, const MillState&) override {}
};

TEST(Containment, NoBodyLeavesLab3dAtSeventyPercentCritical) {
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-3d.toml",
                                 {"drive.speed_percent_critical=70", "simulation.duration=20", "output.rate=50"});
  MillState s = initial_state(m);
  Workspace ws(m);
  Containment c;
  run_simulation(m, s, ws, &c, RunControl{});
  EXPECT_EQ(c.samples, 1001);
  // Overlap with the soft kn = 1e4 N/m liner reaches a few mm under impacts; 1 cm would be a body through the wall.
  EXPECT_LT(c.worst_radial, 0.01) << "m beyond the shell";
  EXPECT_LT(c.worst_axial, 0.01) << "m beyond an end wall";
  RecordProperty("worst_radial_mm", std::to_string(1000 * c.worst_radial));
  RecordProperty("worst_axial_mm", std::to_string(1000 * c.worst_axial));
}

TEST(Containment, ConvexFragmentsStayInLab3dsSliceAtSeventyPercentCritical) {
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-3d-fragments.toml",
                                 {"simulation.duration=3", "simulation.settle_time=0.8", "output.rate=50"});
  ASSERT_EQ(m.backend, CollisionBackend::Bullet);
  ASSERT_EQ(m.bodies[0].shape, Shape::Hull);
  MillState s = initial_state(m);
  Workspace ws(m);
  Containment c;
  const RunResult r = run_simulation(m, s, ws, &c, RunControl{});
  EXPECT_TRUE(r.failed.empty()) << r.failed;
  EXPECT_EQ(c.samples, 151);  // 3 s at 50 Hz: more than a revolution at 2.5 rad/s
  EXPECT_LT(c.worst_radial, 0.01) << "m beyond the shell";
  EXPECT_LT(c.worst_axial, 0.01) << "m beyond an end wall";
  RecordProperty("worst_radial_mm", std::to_string(1000 * c.worst_radial));
  RecordProperty("worst_axial_mm", std::to_string(1000 * c.worst_axial));
}

}  // namespace
}  // namespace millsim::test
