// `compare` says when its two sides are not the same kind of mill or body
// (analysis/measure/configuration_check.hpp), before it prints any number.
#include <gtest/gtest.h>

#include "measure/configuration_check.hpp"
#include "test_io.hpp"

namespace millsim::measure {
namespace {

nlohmann::json side(double speed, const std::string& shape, double mass, bool planar) {
  return {{"body_mass_kg", mass},
          {"window_revolutions", 30.0},
          {"configuration",
           {{"speed_percent_critical", speed}, {"mill_radius_m", 0.762}, {"mill_length_m", 0.1016},
            {"body_shape", shape}, {"body_diameter_m", 0.115}, {"lifters", 12}, {"planar", planar}}}};
}

bool has(const std::vector<std::string>& v, const std::string& what) {
  for (const auto& s : v)
    if (s.find(what) != std::string::npos) return true;
  return false;
}

TEST(ConfigurationCheck, NamesEachDifferenceAndNothingElse) {
  EXPECT_TRUE(configuration_mismatches(side(38, "cylinder", 0.66, false), side(38.5, "cylinder", 0.66, false)).empty())
      << "38.5 % is within 2 % of 38 %";
  const auto m = configuration_mismatches(side(38, "cylinder", 0.66, false), side(60, "sphere", 1.17, true), "lab", "run");
  EXPECT_EQ(m.size(), 4u);
  EXPECT_TRUE(has(m, "mill speed differs: lab 38 % critical, run 60 % critical"));
  EXPECT_TRUE(has(m, "body shape differs: lab cylinder, run sphere"));
  EXPECT_TRUE(has(m, "configuration differs: lab free 3D, run planar (2D)"));
  EXPECT_TRUE(has(m, "instrumented body mass differs"));
  nlohmann::json shortw = side(38, "cylinder", 0.66, false);
  shortw["window_revolutions"] = 4.4;
  EXPECT_TRUE(has(configuration_mismatches(shortw, side(38, "cylinder", 0.66, false)), "window too short: A holds 4.4 revolutions"));
  // A published section has no configuration: only what both sides know is checked.
  EXPECT_TRUE(configuration_mismatches(nlohmann::json::object(), side(60, "sphere", 1.17, true)).empty());
}

TEST(ConfigurationCheck, CompareWarnsForADiskAt38AgainstABallAt60) {
  test::TempDir d;
  const std::string scenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes/";
  const std::string quick = " -q --set simulation.duration=5 --set simulation.settle_time=0.3";
  ASSERT_EQ(test::run_millsim(d, "run " + scenes + "lab-2d.toml --out " + d / "disk.h5" + quick).rc, 0);
  ASSERT_EQ(test::run_millsim(d, "run " + scenes + "lab-3d-slice.toml --out " + d / "ball.h5" + quick +
                                     " --set charge.fill_fraction=0.05").rc, 0);
  const test::CliResult r = test::run_millsim(d, "compare " + d / "disk.h5" + " " + d / "ball.h5" + " --json " + d / "c.json");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning: compare: mill speed differs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("body shape differs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mill length differs"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("E_p.mean"), std::string::npos) << "the comparison is still printed";
  EXPECT_NE(test::read_text(d / "c.json").find("configuration_warnings"), std::string::npos);
}

}  // namespace
}  // namespace millsim::measure
