// Threads and the neighbour list (issue 15):
//  - the Verlet list finds exactly the contacts a fresh cell-list search finds, step
//    after step on a settling, turning lab-3d charge and on lab-2d's cylinders, while
//    rebuilding far less often than every step;
//  - the step gives the same bytes for 1, 2 and 3 threads (positions, velocities,
//    attitudes, spins, the energy books, the motor torque), both from the same seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <tuple>

#include "collision/detector.hpp"
#include "dynamics/initial_state.hpp"
#include "dynamics/step.hpp"
#include "dynamics/workspace.hpp"
#include "scene/load_scene.hpp"
#include "same_run.hpp"

namespace millsim::test {
namespace {

std::string scene(const char* name) { return std::string(MILLSIM_SOURCE_DIR) + "/scenes/" + name; }

std::vector<RawContact> sorted(std::vector<RawContact> v) {
  std::sort(v.begin(), v.end(), [](const RawContact& x, const RawContact& y) {
    return std::tie(x.a, x.b, x.point.x(), x.point.y(), x.point.z()) <
           std::tie(y.a, y.b, y.point.x(), y.point.y(), y.point.z());
  });
  return v;
}

// Steps the scene with its Verlet list; at every step a detector that rebuilds every
// step (skin 0) looks at the same state. Returns the listed detector's rebuilds.
std::uint64_t compare_with_fresh_search(const MillModel& m, int warm, int steps, std::size_t& contacts_seen) {
  MillState s = initial_state(m);
  Workspace ws(m);
  for (int k = 0; k < warm; ++k) step(m, s, ws);
  MillModel fresh_model = m;
  fresh_model.neighbour_skin = 0;
  auto fresh = make_analytic_detector(fresh_model);
  auto listed = make_analytic_detector(m);
  std::vector<RawContact> a, b;
  for (int k = 0; k < steps; ++k) {
    step(m, s, ws);
    a.clear();
    b.clear();
    listed->detect(m, s, a);
    fresh->detect(fresh_model, s, b);
    const auto sa = sorted(a), sb = sorted(b);
    EXPECT_EQ(sa.size(), sb.size()) << "step " << k;
    if (sa.size() != sb.size()) return 0;
    for (std::size_t i = 0; i < sa.size(); ++i) {
      EXPECT_EQ(sa[i].a, sb[i].a);
      EXPECT_EQ(sa[i].b, sb[i].b);
      EXPECT_EQ(sa[i].depth, sb[i].depth);
      EXPECT_EQ(sa[i].normal, sb[i].normal);
    }
    contacts_seen += sa.size();
  }
  return listed->list_builds() - 1;  // the first build is at the first call
}

TEST(NeighbourList, FindsEveryContactAFreshSearchFindsOnLab3d) {
  // The charge fallen from the placement lattice (0.5 s), then the drive at speed: balls
  // land, bounce, and turn with the mill and its lifters.
  const MillModel m = load_scene(scene("lab-3d.toml"), {"simulation.settle_time=0.5", "drive.ramp_time=0"});
  std::size_t contacts = 0;
  const int steps = 1500;
  const std::uint64_t builds = compare_with_fresh_search(m, static_cast<int>(0.45 / m.dt), steps, contacts);
  EXPECT_GT(contacts, 1000u * steps);  // a packed charge, not a test of nothing
  EXPECT_GT(builds, 1u);
  EXPECT_LT(builds, static_cast<std::uint64_t>(steps / 5));
  RecordProperty("list_builds", std::to_string(builds));
}

TEST(NeighbourList, FindsEveryContactAFreshSearchFindsOnLab2dsCylinders) {
  const MillModel m = load_scene(scene("lab-2d.toml"), {"simulation.settle_time=0.3", "drive.ramp_time=0"});
  std::size_t contacts = 0;
  const int steps = 1500;
  const std::uint64_t builds = compare_with_fresh_search(m, static_cast<int>(0.25 / m.dt), steps, contacts);
  EXPECT_GT(contacts, 20u * steps);
  EXPECT_LT(builds, static_cast<std::uint64_t>(steps / 5));
}

using Outcome = Stepped;

Outcome run_with_threads(const std::string& path, int threads, int steps) {
  const MillModel m = load_scene(path, {"simulation.settle_time=0.05", "drive.ramp_time=0",
                                        "simulation.threads=" + std::to_string(threads)});
  EXPECT_EQ(m.threads, threads);
  return run_steps(m, steps);
}

void expect_identical(const Outcome& one, const Outcome& other) {
  EXPECT_TRUE(same_bytes(one.s.x, other.s.x));
  EXPECT_TRUE(same_bytes(one.s.v, other.s.v));
  EXPECT_TRUE(same_bytes(one.s.w, other.s.w));
  EXPECT_TRUE(same_bytes(one.s.q, other.s.q));
  EXPECT_EQ(one.torque_sum, other.torque_sum);
  EXPECT_EQ(one.s.energy.diss_t, other.s.energy.diss_t);
  EXPECT_EQ(one.s.energy.kick, other.s.energy.kick);
  EXPECT_EQ(one.s.energy.work_in, other.s.energy.work_in);
  EXPECT_EQ(one.s.contacts.size(), other.s.contacts.size());
}

TEST(Threads, TheStepGivesTheSameBytesForOneTwoAndThreeThreads) {
  const int steps = 2500;  // 0.05 s of settling, then the drive: thousands of contacts per step
  const Outcome one = run_with_threads(scene("lab-3d.toml"), 1, steps);
  const Outcome two = run_with_threads(scene("lab-3d.toml"), 2, steps);
  const Outcome three = run_with_threads(scene("lab-3d.toml"), 3, steps);
  EXPECT_GT(one.s.contacts.size(), 1000u);
  expect_identical(one, two);
  expect_identical(one, three);
  // The same thread count twice: nothing depends on timing or scheduling.
  const Outcome again = run_with_threads(scene("lab-3d.toml"), 2, steps);
  expect_identical(two, again);
}

TEST(Threads, CylindersInPlanarModeGiveTheSameBytesForAnyThreadCount) {
  const Outcome one = run_with_threads(scene("lab-2d-planar.toml"), 1, 3000);
  const Outcome two = run_with_threads(scene("lab-2d-planar.toml"), 2, 3000);
  expect_identical(one, two);
}

}  // namespace
}  // namespace millsim::test
