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
    EXPECT_TRUE(diagnose::reject_library_outliers(g).empty());
    EXPECT_EQ(g.runs, before.runs);
  }
}

// Heavy tails that are not another regime stay: a Student-t with 3 dof reaches 8 sd
// now and then, not 10 robust sd (7.5 sd) often. Here 5 of 330 runs are pushed 6 sd
// out, a little beyond what E_r.sd shows in lab-2d's library.
TEST(DiagnoseRobust, AHeavyTailIsNotAnotherRegime) {
  Groups g = gaussian_library(2);
  for (auto [k, i] : {std::pair{0, 1}, {3, 2}, {9, 0}, {30, 4}, {55, 3}}) g.runs[k][i]["r"] += 6 * 0.01;
  const Groups before = g;
  EXPECT_TRUE(diagnose::reject_library_outliers(g).empty());
  EXPECT_EQ(g.runs, before.runs);
}

TEST(DiagnoseRobust, ThreeRunsInAnotherRegimeDoNotSetTheNoise) {
  Groups g = gaussian_library(3);
  const double clean = pooled_sd(g, "r");
  // The disk a layer in, 100 seed sd inside the others, in 3 of 330 runs (lab-2d's
  // library: 3 of 484, 120 sd).
  for (auto [k, i] : {std::pair{0, 4}, {17, 2}, {40, 0}}) g.runs[k][i]["r"] -= 100 * 0.01;
  const double raw = pooled_sd(g, "r");
  EXPECT_GT(raw, 8 * clean);  // what a Gaussian model makes of them
  std::vector<double> setting;
  for (const auto& r : g.runs[17]) setting.push_back(r.at("r"));
  std::sort(setting.begin(), setting.end());
  const auto c = diagnose::reject_library_outliers(g);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.at("r"), 3);
  // Each now sits at its setting's median: the scatter is the other runs'.
  EXPECT_DOUBLE_EQ(g.runs[17][2].at("r"), setting[2]);
  EXPECT_NEAR(pooled_sd(g, "r"), clean, 0.02 * clean);
}

TEST(DiagnoseRobust, APieceBeyondEightSdIsLeftOutOfTheMean) {
  const diagnose::PieceMean p = diagnose::piece_mean({1.0, 1.1, 0.9, 1.05, 0.1}, 0.1);
  EXPECT_DOUBLE_EQ(p.value, (1.0 + 1.1 + 0.9 + 1.05) / 4);
  EXPECT_EQ(p.used, (std::vector<int>{0, 1, 2, 3}));
  // Within 8 sd of the median (1.0) it stays: 0.25 is 7.5 sd off.
  EXPECT_EQ(diagnose::piece_mean({1.0, 1.1, 0.9, 1.05, 0.25}, 0.1).used.size(), 5u);
  // Three pieces are not judged, nor pieces without a scale.
  EXPECT_DOUBLE_EQ(diagnose::piece_mean({1.0, 1.1, 0.1}, 0.1).value, 2.2 / 3);
  EXPECT_EQ(diagnose::piece_mean({1.0, 1.1, 0.9, 0.1}, 0.0).used.size(), 4u);
}

nlohmann::json piece(double a, double r) {
  return {{"E_p", {{"mean", a}}}, {"track_profile", {{"x_mean_m", r}}}, {"window_s", {0.0, 60.0}}};
}

// A lab of five 60 s pieces, one with its track in the other regime: that measurand
// is the other four's mean, with the variance of a mean of four; its covariance with
// a measurand of all five pieces is what the four shared pieces carry, S / 5.
TEST(DiagnoseRobust, ALabPieceInAnotherRegimeIsLeftOutAndItsNoiseFollows) {
  Groups g = gaussian_library(5);
  for (auto& grp : g.runs)
    for (auto& r : grp) {
      r["E_p.mean"] = r.at("a");
      r["track.x_mean_m"] = r.at("r");
    }
  const diagnose::NoiseModel nm = diagnose::noise_model(g, {"E_p.mean", "track.x_mean_m"});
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
  EXPECT_NEAR(L.y[0], 10.0, 1e-12);
  EXPECT_NEAR(L.y[1], 0.70 + 0.125 * s, 1e-12);
  ASSERT_TRUE(L.pieces_left_out.count("track.x_mean_m"));
  EXPECT_EQ(L.pieces_left_out.at("track.x_mean_m"), (std::vector<int>{3}));
  EXPECT_EQ(L.pieces_left_out.count("E_p.mean"), 0u);
  EXPECT_NEAR(L.cov(0, 0), nm.cov(0, 0) / 5, 1e-12 * nm.cov(0, 0));
  EXPECT_NEAR(L.cov(1, 1), nm.cov(1, 1) / 4, 1e-12 * nm.cov(1, 1));
  EXPECT_NEAR(L.cov(0, 1), nm.cov(0, 1) / 5, 1e-12 * std::abs(nm.cov(0, 0)));
}

TEST(DiagnoseRobust, TheLongRunsTakeTheSamePieceRule) {
  Groups g = gaussian_library(6);
  const diagnose::NoiseModel nm = diagnose::noise_model(g, {"a", "r"});
  diagnose::SlowNoise slow;
  slow.pieces = 5;
  for (int k = 0; k < 3; ++k) {
    std::vector<std::map<std::string, double>> p;
    for (int i = 0; i < 5; ++i) p.push_back({{"a", 10.0 + 0.1 * i}, {"r", i == k ? 0.6 : 0.7}});
    slow.runs.push_back({{"a", 10.2}, {"r", 0.68}});
    slow.per_piece.push_back(p);
  }
  const diagnose::SlowNoise ruled = diagnose::under_piece_rule(slow, nm);
  for (const auto& r : ruled.runs) {
    EXPECT_NEAR(r.at("r"), 0.7, 1e-12);
    EXPECT_NEAR(r.at("a"), 10.2, 1e-12);
  }
  // Without the pieces kept, the means are the cache's.
  slow.per_piece.clear();
  EXPECT_DOUBLE_EQ(diagnose::under_piece_rule(slow, nm).runs[0].at("r"), 0.68);
}

}  // namespace
}  // namespace millsim::test

namespace millsim::test {
namespace {

// Two confirmation runs have no median: the fitted model's expectation judges them.
TEST(DiagnoseRobust, AConfirmationRunInAnotherRegimeIsLeftOut) {
  Groups g = gaussian_library(7);
  for (auto& grp : g.runs)
    for (auto& r : grp) {
      r["E_p.mean"] = r.at("a");
      r["track.x_mean_m"] = r.at("r");
    }
  const diagnose::NoiseModel nm = diagnose::noise_model(g, {"E_p.mean", "track.x_mean_m"});
  const double s = nm.sd[1];
  diagnose::LabData L;
  L.names = {"E_p.mean", "track.x_mean_m"};
  L.y = Eigen::Vector2d(10.0, 0.70);
  L.cov = Eigen::Matrix2d::Identity() * 1e-6;
  const std::vector<nlohmann::json> runs = {piece(10.2, 0.70 + s), piece(9.9, 0.60)};
  const Eigen::VectorXd expected = Eigen::Vector2d(10.0, 0.70);
  std::map<std::string, std::vector<int>> out;
  const auto gaps = diagnose::gaps_against(L, nm, runs, 0.05, &expected, &out);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_NEAR(gaps[0].model, 10.05, 1e-12);
  EXPECT_NEAR(gaps[1].model, 0.70 + s, 1e-12);
  EXPECT_NEAR(gaps[1].sd, std::sqrt(1e-6 + nm.cov(1, 1)), 1e-12);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(out.at("track.x_mean_m"), (std::vector<int>{1}));
  // Without the expectation, and where every run is far from it, all runs count.
  EXPECT_NEAR(diagnose::gaps_against(L, nm, runs, 0.05)[1].model, 0.65 + 0.5 * s, 1e-12);
  const Eigen::VectorXd far = Eigen::Vector2d(10.0, 0.30);
  EXPECT_NEAR(diagnose::gaps_against(L, nm, runs, 0.05, &far)[1].model, 0.65 + 0.5 * s, 1e-12);
}

}  // namespace
}  // namespace millsim::test
