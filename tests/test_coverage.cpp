// Interval coverage on synthetic data with known answers: for iid normal samples
// the thesis's intervals (Eq. 3.19, 3.21) cover the true mean and sd in 95 +- 2 %
// of 2,000 trials; for a strongly autocorrelated AR(1) series they do not, and the
// correlation-aware (effective sample size) intervals do. And `compare` on the
// thesis's own tables reproduces its verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "stats/intervals.hpp"
#include "stats/moments.hpp"

namespace millsim::stats {
namespace {

bool inside(const Interval& i, double v) { return i.lo <= v && v <= i.hi; }

TEST(Coverage, IidNormalThesisIntervalsCoverNinetyFivePercent) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(3.0, 2.0);
  int mean_hits = 0, sd_hits = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x(200);
    for (double& v : x) v = n(rng);
    const Moments m = moments(x);
    mean_hits += inside(mean_ci_thesis(m), 3.0);
    sd_hits += inside(sd_ci_thesis(m), 2.0);
  }
  EXPECT_NEAR(mean_hits / double(trials), 0.95, 0.02);
  EXPECT_NEAR(sd_hits / double(trials), 0.95, 0.02);
}

TEST(Coverage, Ar1CorrelationAwareIntervalsCoverWhereIidOnesDoNot) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> e(0.0, 1.0);
  const double phi = 0.95, sd_true = 1.0 / std::sqrt(1 - phi * phi);
  int iid_mean = 0, ess_mean = 0, iid_sd = 0, ess_sd = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x(5000);
    double v = e(rng) * sd_true;  // stationary start
    for (double& xi : x) {
      v = phi * v + e(rng);
      xi = v;
    }
    const Moments m = moments(x);
    iid_mean += inside(mean_ci_thesis(m), 0.0);
    ess_mean += inside(mean_ci_ess(x), 0.0);
    iid_sd += inside(sd_ci_thesis(m), sd_true);
    ess_sd += inside(sd_ci_ess(x), sd_true);
  }
  RecordProperty("iid_mean_coverage", std::to_string(iid_mean / double(trials)));
  RecordProperty("ess_mean_coverage", std::to_string(ess_mean / double(trials)));
  EXPECT_LT(iid_mean / double(trials), 0.5) << "independent-sample intervals are far too narrow";
  EXPECT_NEAR(ess_mean / double(trials), 0.95, 0.04);
  EXPECT_LT(iid_sd / double(trials), 0.6);
  EXPECT_NEAR(ess_sd / double(trials), 0.95, 0.05);
}

TEST(Coverage, CompareReproducesTheThesisVerdictsOnItsOwnTables) {
  namespace fs = std::filesystem;
  const std::string data = std::string(MILLSIM_SOURCE_DIR) + "/data/thesis/thesis-data.json";
  ASSERT_TRUE(fs::exists(data)) << data << ": the thesis tables ship with the checkout (docs/thesis-data.md)";
  const fs::path out = fs::temp_directory_path() / ("millsim_verdict_" + std::to_string(::getpid()) + ".json");
  auto verdict = [&](const std::string& sim) {
    const std::string cmd = std::string(MILLSIM_BINARY) + " compare " + data + "#in_situ_2d " + data + "#" + sim +
                            " --json " + out.string() + " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    nlohmann::json j;
    std::ifstream(out) >> j;
    std::map<std::string, bool> v;
    for (const char* k : {"E_p.mean", "E_p.sd", "E_k.mean", "E_k.sd", "E_r.mean", "E_r.sd", "p_W_per_kg.mean",
                          "p_W_per_kg.sd"})
      v[k] = j[k]["overlap"].get<bool>();
    return v;
  };
  // Table 4-11 (best fit) against Table 4-7: agreement on all eight (section 4.2.8).
  for (const auto& [k, ok] : verdict("corsim_best_fit_2d")) EXPECT_TRUE(ok) << k;
  // Table 4-8 (initial): rejected; these are the moments whose published intervals miss.
  const std::map<std::string, bool> expected = {{"E_p.mean", false}, {"E_p.sd", false}, {"E_k.mean", true},
                                                {"E_k.sd", false},   {"E_r.mean", false}, {"E_r.sd", true},
                                                {"p_W_per_kg.mean", true}, {"p_W_per_kg.sd", false}};
  EXPECT_EQ(verdict("corsim_initial_2d"), expected);
  fs::remove(out);
}

}  // namespace
}  // namespace millsim::stats
