// Regime outliers (diagnose/robust.hpp, docs/diagnosis.md): a run or a piece in
// another regime (a lab-2d disk a layer in for a whole minute) must not set the
// noise model or a lab's level, and Gaussian scatter must pass untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "diagnose/features.hpp"
#include "diagnose/fit.hpp"
#include "diagnose/robust.hpp"

namespace millsim::test {
namespace {

using diagnose::Groups;

// A library like lab-2d's: a base of 30 seeds and 60 settings of 5, two measurands
// with seed sd 1 and 0.01 about setting means that differ.
Groups gaussian_library(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  Groups g;
  for (int k = 0; k < 61; ++k) {
    g.label.push_back(k == 0 ? "base" : "e");
    g.strengths.push_back(k == 0 ? std::vector<double>{} : std::vector<double>{static_cast<double>(k)});
    g.runs.emplace_back();
    for (int s = 0; s < (k == 0 ? 30 : 5); ++s)
      g.runs.back().push_back({{"a", 10.0 + 0.1 * k + n01(rng)}, {"r", 0.7 + 0.001 * k + 0.01 * n01(rng)}});
  }
  g.base = 0;
  return g;
}

double pooled_sd(const Groups& g, const std::string& n) {
  const diagnose::NoiseModel nm = diagnose::noise_model(g, {"a", n});
  return nm.sd[1];
}

TEST(DiagnoseRobust, GaussianScatterIsNoRegimeOutlier) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Groups g = gaussian_library(seed);
    const Groups before = g;
    EXPECT_EQ(diagnose::drop_library_outliers(g).runs, 0);
    EXPECT_EQ(g.runs, before.runs);
  }
}

// Heavy tails that are not another regime stay: 5 of 330 runs pushed 6 sd out, a
// little beyond what E_r.sd shows in lab-2d's library (7.5 sd is the line).
TEST(DiagnoseRobust, AHeavyTailIsNotAnotherRegime) {
  Groups g = gaussian_library(2);
  for (auto [k, i] : {std::pair{0, 1}, {3, 2}, {9, 0}, {30, 4}, {55, 3}}) g.runs[k][i]["r"] += 6 * 0.01;
  const Groups before = g;
  EXPECT_EQ(diagnose::drop_library_outliers(g).runs, 0);
  EXPECT_EQ(g.runs, before.runs);
}

TEST(DiagnoseRobust, ThreeRunsInAnotherRegimeLeaveTheLibrary) {
  Groups g = gaussian_library(3);
  const double clean = pooled_sd(g, "r");
  // The disk a layer in, 100 seed sd inside the others, in 3 of 330 runs (lab-2d's
  // library: 3 of 484, 120 sd). Their other measurand is left as it was.
  for (auto [k, i] : {std::pair{0, 4}, {17, 2}, {40, 0}}) g.runs[k][i]["r"] -= 100 * 0.01;
  const double raw = pooled_sd(g, "r");
  EXPECT_GT(raw, 8 * clean);  // what a Gaussian model makes of them
  const auto kept_a = g.runs[17][3].at("a");
  const auto lo = diagnose::drop_library_outliers(g);
  EXPECT_EQ(lo.runs, 3);
  ASSERT_EQ(lo.by_measurand.size(), 1u);
  EXPECT_EQ(lo.by_measurand.at("r"), 3);
  // The whole run leaves its setting, both measurands.
  EXPECT_EQ(g.runs[0].size(), 29u);
  EXPECT_EQ(g.runs[17].size(), 4u);
  EXPECT_EQ(g.runs[40].size(), 4u);
  EXPECT_EQ(g.runs[17][2].at("a"), kept_a);
  // Without them the scatter is the others': within the sampling of 3 fewer runs.
  EXPECT_NEAR(pooled_sd(g, "r"), clean, 0.02 * clean);
}

TEST(DiagnoseRobust, ASettingOfTwoSeedsIsNotJudged) {
  Groups g = gaussian_library(4);
  g.runs[5].resize(2);
  g.runs[5][1]["r"] -= 1.0;
  EXPECT_EQ(diagnose::drop_library_outliers(g).runs, 0);
  EXPECT_EQ(g.runs[5].size(), 2u);
}

nlohmann::json piece(double a, double r) {
  return {{"E_p", {{"mean", a}}}, {"track_profile", {{"x_mean_m", r}}}, {"window_s", {0.0, 60.0}}};
}

diagnose::NoiseModel two_measurands(Groups g) {
  for (auto& grp : g.runs)
    for (auto& r : grp) {
      r["E_p.mean"] = r.at("a");
      r["track.x_mean_m"] = r.at("r");
    }
  return diagnose::noise_model(g, {"E_p.mean", "track.x_mean_m"});
}

TEST(DiagnoseRobust, APieceBeyondEightSdOfThePiecesMedianIsLeftOutWhole) {
  const diagnose::NoiseModel nm = two_measurands(gaussian_library(8));
  const double s = nm.sd[1];
  auto p = [](double a, double r) { return std::map<std::string, double>{{"E_p.mean", a}, {"track.x_mean_m", r}}; };
  EXPECT_EQ(diagnose::regime_pieces({p(10, 0.7), p(10.5, 0.7 + s), p(9.5, 0.7 - s), p(10.2, 0.7 - 9 * s), p(9.8, 0.7)}, nm),
            (std::vector<int>{0, 1, 2, 4}));
  // 7.5 sd out stays.
  EXPECT_EQ(diagnose::regime_pieces({p(10, 0.7), p(10.5, 0.7 + s), p(9.5, 0.7 - s), p(10.2, 0.7 - 7.5 * s), p(9.8, 0.7)}, nm).size(), 5u);
  // A longer piece has a smaller sd: sd_scale sqrt(60 / 240) halves the line.
  EXPECT_EQ(diagnose::regime_pieces({p(10, 0.7), p(10.5, 0.7 + s), p(9.5, 0.7 - s), p(10.2, 0.7 - 5 * s), p(9.8, 0.7)}, nm, 0.5),
            (std::vector<int>{0, 1, 2, 4}));
  // Three pieces are not judged.
  EXPECT_EQ(diagnose::regime_pieces({p(10, 0.7), p(10.5, 0.7 + s), p(10.2, 0.7 - 90 * s)}, nm).size(), 3u);
}

// A lab of five 60 s pieces, one with its track in the other regime: every measurand
// is the other four's mean, with the noise of four pieces.
TEST(DiagnoseRobust, ALabPieceInAnotherRegimeIsLeftOutAndItsNoiseFollows) {
  const diagnose::NoiseModel nm = two_measurands(gaussian_library(5));
  const double s = nm.sd[1];
  std::vector<nlohmann::json> parts = {piece(10.0, 0.70), piece(10.5, 0.70 + s), piece(9.5, 0.70 - s),
                                       piece(10.2, 0.60), piece(9.8, 0.70 + 0.5 * s)};
  nlohmann::json lab = piece(10.0, 0.68);
  lab["window_s"] = {0.0, 300.0};
  diagnose::add_pieces(lab, parts, 0.0, 60.0);
  ASSERT_EQ(diagnose::per_piece(lab).size(), 5u);
  EXPECT_DOUBLE_EQ(diagnose::per_piece(lab)[3].at("track.x_mean_m"), 0.60);

  const diagnose::LabData L = diagnose::lab_data(lab, "lab", nm, 60.0, nullptr);
  ASSERT_EQ(L.names, (std::vector<std::string>{"E_p.mean", "track.x_mean_m"}));
  EXPECT_EQ(L.pieces_left_out, (std::vector<int>{3}));
  EXPECT_NEAR(L.y[0], (10.0 + 10.5 + 9.5 + 9.8) / 4, 1e-12);
  EXPECT_NEAR(L.y[1], 0.70 + 0.125 * s, 1e-12);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) EXPECT_NEAR(L.cov(a, b), nm.cov(a, b) / 4, 1e-12 * nm.cov(a, a));
  // All five in one regime: the plain means and the noise of five.
  parts[3] = piece(10.2, 0.70);
  nlohmann::json calm = piece(10.0, 0.70);
  calm["window_s"] = {0.0, 300.0};
  diagnose::add_pieces(calm, parts, 0.0, 60.0);
  const diagnose::LabData C = diagnose::lab_data(calm, "lab", nm, 60.0, nullptr);
  EXPECT_TRUE(C.pieces_left_out.empty());
  EXPECT_NEAR(C.y[0], 10.0, 1e-12);
  EXPECT_NEAR(C.cov(1, 1), nm.cov(1, 1) / 5, 1e-12 * nm.cov(1, 1));
}

TEST(DiagnoseRobust, TheLongRunsTakeTheSamePieceRule) {
  const diagnose::NoiseModel nm = two_measurands(gaussian_library(6));
  diagnose::SlowNoise slow;
  slow.pieces = 5;
  for (int k = 0; k < 3; ++k) {
    std::vector<std::map<std::string, double>> p;
    for (int i = 0; i < 5; ++i) p.push_back({{"E_p.mean", 10.0 + 0.1 * i}, {"track.x_mean_m", i == k ? 0.6 : 0.7}});
    slow.runs.push_back({{"E_p.mean", 10.2}, {"track.x_mean_m", 0.68}});
    slow.per_piece.push_back(p);
  }
  const diagnose::SlowNoise ruled = diagnose::under_piece_rule(slow, nm);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(ruled.runs[k].at("track.x_mean_m"), 0.7, 1e-12);
    EXPECT_NEAR(ruled.runs[k].at("E_p.mean"), (5 * 10.2 - (10.0 + 0.1 * k)) / 4, 1e-12);
  }
  // Without the pieces kept, the means are the cache's.
  slow.per_piece.clear();
  EXPECT_DOUBLE_EQ(diagnose::under_piece_rule(slow, nm).runs[0].at("track.x_mean_m"), 0.68);
}

// Two confirmation runs have no median: the fitted model's expectation judges them.
TEST(DiagnoseRobust, AConfirmationRunInAnotherRegimeIsLeftOut) {
  const diagnose::NoiseModel nm = two_measurands(gaussian_library(7));
  const double s = nm.sd[1];
  diagnose::LabData L;
  L.names = {"E_p.mean", "track.x_mean_m"};
  L.y = Eigen::Vector2d(10.0, 0.70);
  L.cov = Eigen::Matrix2d::Identity() * 1e-6;
  const std::vector<nlohmann::json> runs = {piece(10.2, 0.70 + s), piece(9.9, 0.60)};
  const Eigen::VectorXd expected = Eigen::Vector2d(10.0, 0.70);
  std::vector<int> out;
  const auto gaps = diagnose::gaps_against(L, nm, runs, 0.05, &expected, &out);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_NEAR(gaps[0].model, 10.2, 1e-12);  // the whole run is out
  EXPECT_NEAR(gaps[1].model, 0.70 + s, 1e-12);
  EXPECT_NEAR(gaps[1].sd, std::sqrt(1e-6 + nm.cov(1, 1)), 1e-12);
  EXPECT_EQ(out, (std::vector<int>{1}));
  // Without the expectation, and where every run is far from it, all runs count.
  EXPECT_NEAR(diagnose::gaps_against(L, nm, runs, 0.05)[1].model, 0.65 + 0.5 * s, 1e-12);
  const Eigen::VectorXd far = Eigen::Vector2d(10.0, 0.30);
  EXPECT_NEAR(diagnose::gaps_against(L, nm, runs, 0.05, &far)[1].model, 0.65 + 0.5 * s, 1e-12);
}

}  // namespace
}  // namespace millsim::test
