// Configuration comparisons (docs/2d-vs-3d.md): the transition reading against curves
// with a known breakpoint, and `millsim compare-configs` end to end on a short plan.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "configs/transition.hpp"
#include "test_io.hpp"

namespace millsim::configs {
namespace {

// y = a + s1 (x - x0) below x0, s2 (x - x0) above, at the given speeds, `seeds` noisy replicates each.
Curve kinked(double x0, double s1, double s2, double noise, int seeds, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> e(0.0, noise);
  Curve c;
  for (double x : {40.0, 55.0, 70.0, 85.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0, 160.0, 175.0, 200.0}) {
    CurvePoint p;
    p.speed = x;
    for (int k = 0; k < seeds; ++k) p.values.push_back(2.0 + (x < x0 ? s1 : s2) * (x - x0) + e(g));
    double s = 0;
    for (double v : p.values) s += v;
    p.mean = s / seeds;
    p.n = seeds;
    c.push_back(p);
  }
  return c;
}

TEST(Transition, HingeFindsAKinkBetweenGridSpeedsAndItsSlopes) {
  const Curve c = kinked(137.0, 0.04, -0.01, 0.0, 1, 1);
  std::vector<double> x, y;
  for (const auto& p : c) {
    x.push_back(p.speed);
    y.push_back(p.mean);
  }
  double below = 0, above = 0;
  EXPECT_NEAR(hinge_breakpoint(x, y, &below, &above), 137.0, 0.25);
  EXPECT_NEAR(below, 0.04, 1e-3);
  EXPECT_NEAR(above, -0.01, 1e-3);
}

TEST(Transition, BootstrapIntervalHoldsTheKinkAndNarrowsWithSeeds) {
  // Noise of 0.1 on a kink of 0.05 per percent: the breakpoint is found within a few percent.
  int held = 0;
  double width3 = 0, width12 = 0;
  for (std::uint64_t s = 1; s <= 20; ++s) {
    const Transition t = transition_of(kinked(128.0, 0.05, 0.0, 0.1, 3, s), s, 400);
    held += t.lo <= 128.0 && 128.0 <= t.hi;
    width3 += (t.hi - t.lo) / 20;
    const Transition u = transition_of(kinked(128.0, 0.05, 0.0, 0.1, 12, 100 + s), s, 400);
    width12 += (u.hi - u.lo) / 20;
  }
  EXPECT_GE(held, 16) << "of 20: a 95 % interval from 3 seeds (the bootstrap runs narrow with so few)";
  EXPECT_LT(width12, 0.75 * width3);
}

TEST(Transition, CrossingOfALevelIsInterpolatedBetweenSpeeds) {
  Curve c;
  for (double x : {100.0, 110.0, 120.0, 130.0}) {
    CurvePoint p;
    p.speed = x;
    p.mean = (x - 100.0) / 40.0;  // 0.5 at 120
    p.values = {p.mean};
    p.n = 1;
    c.push_back(p);
  }
  const Transition t = crossing_of(c, 0.5, 1);
  EXPECT_DOUBLE_EQ(t.speed, 120.0);
  EXPECT_TRUE(std::isnan(t.lo)) << "one seed: no interval";
  EXPECT_TRUE(std::isnan(crossing_of(c, 2.0, 1).speed)) << "never reached";
}

TEST(CompareConfigs, ShortPlanRunsBothConfigurationsAndReports) {
  test::TempDir d;
  const std::string scenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes/";
  {
    std::ofstream p(d / "plan.toml");
    p << "speeds = [60.0, 120.0, 180.0, 240.0]\nprofile_speeds = [60.0, 240.0]\nseeds = 1\n"
         "set = [\"simulation.duration=6\", \"simulation.settle_time=0.5\", \"drive.ramp_time=0.5\"]\n"
         "[[configs]]\nname = \"planar\"\nscene = \"" << scenes << "lab-2d-planar.toml\"\n"
         "[[configs]]\nname = \"free\"\nlabel = \"short mill 3D\"\nscene = \"" << scenes << "lab-2d.toml\"\n";
  }
  const test::CliResult r = test::run_millsim(d, "compare-configs " + d / "plan.toml" + " --out " + d / "study" + " -j 2 -q");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  std::ifstream in(d / "study/report/report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["configs"].size(), 2u);
  for (const auto& c : j["configs"]) {
    EXPECT_EQ(c["runs"].get<int>(), 4) << c["name"];
    const auto& f = c["curves"]["centrifuged"];
    ASSERT_EQ(f.size(), 4u) << c["name"] << " " << f.dump();
    // At 60 % nothing rides round with the shell; at 240 % most of the charge does.
    EXPECT_LT(f[0]["mean"].get<double>(), 0.1) << c["name"];
    EXPECT_GT(f[3]["mean"].get<double>(), 0.6) << c["name"];
    // E_p per kg grows with speed as the charge is lifted; power per kg is positive.
    EXPECT_GT(c["curves"]["Ep_mean"][3]["mean"].get<double>(), c["curves"]["Ep_mean"][0]["mean"].get<double>());
    EXPECT_GT(c["curves"]["power_W_per_kg"][0]["mean"].get<double>(), 0.0);
    EXPECT_FALSE(c["transitions"]["mean_energy"]["speed_percent"].is_null());
  }
  // The planar runs really were planar, and the free ones were not; the sweep's own plan is kept.
  EXPECT_EQ(j["configs"][0]["configuration"]["planar"], true);
  EXPECT_EQ(j["configs"][1]["configuration"]["planar"], false);
  EXPECT_EQ(j["configs"][1]["configuration"]["body_shape"], "cylinder");
  EXPECT_NE(test::read_text(d / "study/configs/planar/plan.toml").find("drive.speed_percent_critical"), std::string::npos);
  for (const char* f : {"curves.png", "charge.png", "profiles.png", "transitions.png", "points.csv", "runs.csv", "transitions.csv"})
    EXPECT_TRUE(std::filesystem::file_size(d / (std::string("study/report/") + f)) > 0) << f;
  // Resuming runs nothing new and reports the same numbers.
  const test::CliResult again = test::run_millsim(d, "compare-configs " + d / "plan.toml" + " --out " + d / "study" + " -q");
  ASSERT_EQ(again.rc, 0) << again.err;
  std::ifstream in2(d / "study/report/report.json");
  EXPECT_EQ(nlohmann::json::parse(in2)["configs"], j["configs"]);
}

TEST(CompareConfigs, BadPlansAreRefusedNamingTheKey) {
  test::TempDir d;
  const std::string scene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
  auto refused = [&](const std::string& text) {
    std::ofstream(d / "plan.toml") << text;
    const test::CliResult r = test::run_millsim(d, "compare-configs " + d / "plan.toml" + " --out " + d / "study" + " -q");
    EXPECT_NE(r.rc, 0);
    EXPECT_FALSE(std::filesystem::exists(d / "study/report")) << text;
    return r.err;
  };
  EXPECT_NE(refused("speeds = [60.0, 50.0, 70.0, 80.0]\n[[configs]]\nname = \"a\"\nscene = \"" + scene + "\"\n").find("speeds: must increase"),
            std::string::npos);
  EXPECT_NE(refused("speeds = [60.0, 70.0, 80.0, 90.0]\n[[configs]]\nname = \"a b\"\nscene = \"" + scene + "\"\n").find("configs.0.name"),
            std::string::npos);
  EXPECT_NE(refused("speeds = [60.0, 70.0, 80.0, 90.0]\n[[configs]]\nname = \"a\"\nscene = \"" + scene +
                    "\"\nset = [\"contact.no_such=1\"]\n")
                .find("contact.no_such"),
            std::string::npos);
  // A configuration's own speeds must be the plan's: curves are compared speed by speed.
  EXPECT_NE(refused("speeds = [60.0, 70.0, 80.0, 90.0]\n[[configs]]\nname = \"a\"\nscene = \"" + scene +
                    "\"\nspeeds = [60.0, 75.0, 80.0, 90.0]\n")
                .find("configs.0.speeds: each must be one of the plan's speeds"),
            std::string::npos);
}

}  // namespace
}  // namespace millsim::configs
