// Claim: the load on each mill part. Per part, the motor's share of the torque
// and the charge's force, averaged over each output interval like the drive
// torque: the shares add up to the drive torque (computed apart, from the sum of
// all contact moments), and over a window in which the charge circulates steadily
// the parts together carry its weight (Newton: its mean acceleration is ~0).
#include <gtest/gtest.h>

#include "dynamics/initial_state.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"

namespace millsim::test {
namespace {

struct PartTrace final : RunObserver {
  std::vector<double> t;
  std::vector<IntervalMeans> rows;
  void on_output(const MillModel&, const MillState& s, const IntervalMeans& m) override {
    t.push_back(s.time);
    rows.push_back(m);
  }
  void on_instrumented(const MillModel&, const MillState&) override {}
};

TEST(PartLoads, SharesAddUpToTheDriveTorqueAndThePartsCarryTheCharge) {
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml",
                                 {"simulation.duration=6", "simulation.settle_time=0.5"});
  MillState s = initial_state(m);
  Workspace ws(m);
  PartTrace tr;
  run_simulation(m, s, ws, &tr, RunControl{});
  ASSERT_EQ(m.parts.size(), 3u);
  double worst = 0, scale = 0;
  Vec3 force = Vec3::Zero();
  double shell = 0, total = 0;
  int n = 0;
  for (std::size_t i = 0; i < tr.rows.size(); ++i) {
    const IntervalMeans& r = tr.rows[i];
    double sum = 0;
    for (double p : r.part_torque) sum += p;
    worst = std::max(worst, std::abs(sum - r.torque));
    scale = std::max(scale, std::abs(r.torque));
    if (tr.t[i] > 3.0) {  // after the spin-up
      for (const Vec3& f : r.part_force) force += f;
      shell += r.part_torque[0];
      total += r.torque;
      ++n;
    }
  }
  ASSERT_GT(scale, 10.0);
  EXPECT_LT(worst, 1e-9 * scale);
  double weight = 0;
  for (const auto& b : m.bodies) weight += b.mass * m.gravity.norm();
  force /= n;
  EXPECT_NEAR(force.y(), -weight, 0.03 * weight) << "the parts must carry the charge's weight";
  EXPECT_LT(std::abs(force.z()), 0.02 * weight) << "the end walls push back and forth equally";
  // The shell and its lifters drive most of the charge; the end walls' friction the rest.
  EXPECT_GT(shell / total, 0.8);
  EXPECT_LT(shell / total, 1.0);
  std::printf("[part loads] shell share %.3f, mean force (%.2f, %.2f, %.2f) N, weight %.2f N\n", shell / total,
              force.x(), force.y(), force.z(), weight);
}

}  // namespace
}  // namespace millsim::test
