// Absurd numbers are refused before a run, with one line naming the key: a step
// count beyond 1e10 (duration 1e300, dt 1e-300), a charge the mill cannot hold,
// a duplicate instrumented name; and every run prints its estimate first.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "test_io.hpp"

namespace millsim::test {
namespace {

CliResult millsim_run(const TempDir& d, const std::string& args) {
  return run_millsim(d, "run " + std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml " + args + " -o " + d / "out.h5");
}

TEST(RunLimits, AbsurdNumbersAreRefusedBeforeTheRun) {
  TempDir d;
  const std::vector<std::pair<std::string, std::string>> rows = {
      {"--duration 1e300", "millsim: error: --duration 1e300: 1.5 s settling + 1e+300 s driven at dt = 0.0003374 s is "},
      {"--set simulation.dt=1e-300", "millsim: error: --set simulation.dt: 1.5 s settling + 20 s driven at dt = 1e-300 s"},
      {"--duration 1e7", "millsim: error: --duration 1e7: 1.5 s settling + 1e+07 s driven at dt = 0.0003374 s is 2.964e+10 steps, more than 1e+10"},
      {"--set charge.count=10000000", "millsim: error: --set charge.count: 10000000 bodies do not fit in the mill (room for at most 143"},
      {"--set instrumented.1.name='\"disk_1\"'", "millsim: error: --set instrumented.1.name: \"disk_1\" names another [[instrumented]] body"},
  };
  for (const auto& [args, first] : rows) {
    const CliResult r = millsim_run(d, args);
    EXPECT_EQ(r.rc, 2) << args;
    EXPECT_EQ(r.err.rfind(first, 0), 0u) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": one line\n" << r.err;
    EXPECT_EQ(left_with_prefix(d, "out.h5"), "") << args;
  }
}

TEST(RunLimits, TheEstimateComesFirst) {
  TempDir d;
  const CliResult r = millsim_run(d, "--duration 0.2 --set simulation.settle_time=0.1");
  ASSERT_EQ(r.rc, 0) << r.err;
  // 0.3 s at dt = 3.374e-4 s: 890 whole steps (the settle rounded up to whole steps).
  EXPECT_EQ(r.err.rfind("millsim run: estimate: 890 steps, ", 0), 0u) << r.err;
}

}  // namespace
}  // namespace millsim::test
