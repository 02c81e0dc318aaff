// Claim: a run whose bodies leave the mill, or whose contacts sink past three
// quarters of a radius, stops with one line saying what, where and when, and
// leaves no file; a healthy run records what the watch saw.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "io/h5file.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

CliResult run_lab2d(const TempDir& d, const std::string& args) {
  return run_millsim(d, "run " + std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml " + args + " --quiet -o " +
                            d / "out.h5");
}

TEST(HealthWatch, EscapesAndDeepOverlapsEndTheRunWithoutAFile) {
  TempDir d;
  const std::string scene = std::string("millsim: error: ") + MILLSIM_SOURCE_DIR + "/scenes/lab-2d.toml: t = ";
  const std::vector<std::pair<std::string, std::string>> rows = {
      // Gravity of 1e30: every body tunnels through the shell in its first driven step.
      {"--set simulation.gravity=[0,-1e30,0] --duration 1 --set simulation.settle_time=0.2", "39 bodies left the mill"},
      // 1e6 % critical: the liner drives bodies into each other faster than the springs hold.
      {"--set drive.speed_percent_critical=1e6 --duration 1 --set simulation.settle_time=0.2",
       "a contact between body "},
  };
  for (const auto& [args, what] : rows) {
    const CliResult r = run_lab2d(d, args);
    EXPECT_EQ(r.rc, 2) << args;
    EXPECT_EQ(r.err.rfind(scene, 0), 0u) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("; no output written"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(left_with_prefix(d, "out."), "") << args;
  }
  // A mesh in mm read as m (scale 1000) no longer gets as far as the watch: the mesh
  // extent check refuses it before the run (docs/reliability.md).
  const CliResult mm = run_lab2d(d, "--set mill.scale=1000 --duration 0.5");
  EXPECT_EQ(mm.rc, 2);
  EXPECT_NE(mm.err.find("mill.radius: 0.762 m, but the mill's shell (its part of least reach) reaches r = 762 m"),
            std::string::npos) << mm.err;
  EXPECT_EQ(left_with_prefix(d, "out."), "");
}

TEST(HealthWatch, AHealthyRunRecordsWhatTheWatchSaw) {
  TempDir d;
  const CliResult r = run_lab2d(d, "--duration 1 --set simulation.settle_time=0.3");
  ASSERT_EQ(r.rc, 0) << r.err;
  io::H5Reader f(d / "out.h5");
  EXPECT_EQ(f.attr_int("/", "max_escaped"), 0);
  const double overlap = f.attr_double("/", "max_overlap_over_radius");
  EXPECT_GT(overlap, 0.01);   // the bed presses into itself under gravity
  EXPECT_LT(overlap, 0.5);
}

}  // namespace
}  // namespace millsim::test
