// measure's E_r_unclipped: the rotational energy from the body's own angular velocity
// (/instrumented/NAME/angular_velocity_body) beside E_r from the gyro as the lab had it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
const std::string kShort = " -q --set simulation.duration=4.0 --set simulation.settle_time=0.5 --set measure.from=1.5";

nlohmann::json measured(const TempDir& d, const std::string& name, const std::string& sets) {
  const CliResult r = run_millsim(d, "run " + kScene + " --out " + d / (name + ".h5") + kShort + sets);
  EXPECT_EQ(r.rc, 0) << r.err;
  const CliResult m = run_millsim(d, "measure " + d / (name + ".h5") + " --body disk_1 --json " + d / (name + ".json"));
  EXPECT_EQ(m.rc, 0) << m.err;
  return nlohmann::json::parse(read_text(d / (name + ".json")));
}

TEST(MeasureUnclipped, AnIdealGyroReadsTheBodysOwnSpin) {
  TempDir d;
  // A gyro without noise or range: the two paths (the instrument's series, the body's
  // angular velocity) must give the same energy.
  const nlohmann::json ideal = measured(d, "ideal", " --set 'instrumented.*.gyro.noise=0' --set 'instrumented.*.gyro.saturate=0'");
  const double a = ideal["E_r"]["mean"].get<double>(), b = ideal["E_r_unclipped"]["mean"].get<double>();
  EXPECT_GT(a, 1e-3);
  EXPECT_NEAR(a, b, 1e-12 * b);
  EXPECT_NEAR(ideal["E_r"]["sd"].get<double>(), ideal["E_r_unclipped"]["sd"].get<double>(), 1e-9 * b);
}

TEST(MeasureUnclipped, TheLabGyrosRangeHidesTheRollingDisksSpin) {
  TempDir d;
  // lab-2d's disks roll at about 5 rad/s about their axis, at the gyro's 5.23 rad/s range:
  // the clipped reading must fall short of the body's energy, by more than noise adds.
  const nlohmann::json lab = measured(d, "lab", "");
  const double clipped = lab["E_r"]["mean"].get<double>(), own = lab["E_r_unclipped"]["mean"].get<double>();
  std::printf("E_r: gyro %.5g J, body %.5g J\n", clipped, own);
  EXPECT_LT(clipped, 0.9 * own);
  // The same motion: the seed fixes it, the instrument only reads it.
  const nlohmann::json ideal = measured(d, "ideal", " --set 'instrumented.*.gyro.noise=0' --set 'instrumented.*.gyro.saturate=0'");
  EXPECT_DOUBLE_EQ(ideal["E_r_unclipped"]["mean"].get<double>(), own);
}

}  // namespace
}  // namespace millsim::test
