// The fast block bootstrap and the one-pass correlated intervals (issue 14 item 9) give what the
// straightforward code gives: a resample built sample by sample with x[(start + j) % n], the draw
// reduced with %, stats::moments on it (the same draws, so the same replicates up to the rounding
// of the power-sum prefixes), and one autocorrelation per function (bit for bit). Past
// kMaxResampledBlocks blocks the bootstrap's large-sample limit stands in for it: checked against
// the resampled interval and against the closed-form standard errors of normal data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "stats/distributions.hpp"
#include "stats/intervals.hpp"
#include "stats/moments.hpp"

namespace {

using namespace millsim::stats;

Interval reference_percentile(std::vector<double> v, double level) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double d) { return !std::isfinite(d); }), v.end());
  if (v.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::sort(v.begin(), v.end());
  return {quantile_sorted(v, 0.5 * (1 - level)), quantile_sorted(v, 0.5 * (1 + level))};
}

// The code before the fix.
BootstrapResult reference_bootstrap(const std::vector<double>& x, std::uint64_t seed, int replicates, std::size_t block,
                                    double level = 0.95) {
  const std::size_t n = x.size();
  BootstrapResult r;
  r.block = block == 0 ? automatic_block_length(x) : std::min(block, n);
  std::mt19937_64 gen(seed);
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max(), limit = max - max % n;
  std::vector<double> y(n), mean(replicates), sd(replicates), skew(replicates), kurt(replicates);
  for (int rep = 0; rep < replicates; ++rep) {
    for (std::size_t pos = 0; pos < n;) {
      std::uint64_t v;
      do v = gen();
      while (v >= limit);
      const std::size_t start = static_cast<std::size_t>(v % n);
      for (std::size_t j = 0; j < r.block && pos < n; ++j) y[pos++] = x[(start + j) % n];
    }
    const Moments m = moments(y);
    mean[rep] = m.mean;
    sd[rep] = m.sd;
    skew[rep] = m.skewness;
    kurt[rep] = m.kurtosis;
  }
  r.mean = reference_percentile(mean, level);
  r.sd = reference_percentile(sd, level);
  r.skewness = reference_percentile(skew, level);
  r.kurtosis = reference_percentile(kurt, level);
  return r;
}

std::vector<double> ar1(std::size_t n, double phi, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> z;
  std::vector<double> x(n);
  double v = 0;
  for (auto& e : x) e = v = phi * v + z(gen) + 2.5;
  return x;
}

void expect_same(const Interval& a, const Interval& b) {
  if (std::isnan(a.lo) || std::isnan(b.lo)) {
    EXPECT_TRUE(std::isnan(a.lo) && std::isnan(b.lo));
    return;
  }
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
}

// Within `rel` of the interval's own scale (its width, or its position when it is a point).
void expect_close(const Interval& a, const Interval& b, double rel = 1e-9) {
  if (std::isnan(a.lo) || std::isnan(b.lo)) {
    EXPECT_TRUE(std::isnan(a.lo) && std::isnan(b.lo));
    return;
  }
  const double scale = std::max({b.hi - b.lo, 1e-3 * std::fabs(b.lo), 1e-5});
  EXPECT_NEAR(a.lo, b.lo, rel * scale);
  EXPECT_NEAR(a.hi, b.hi, rel * scale);
}

double width(const Interval& i) { return i.hi - i.lo; }

TEST(StatsBootstrapSpeedFix, SameAsSampleBySampleResampling) {
  // Lengths of every kind: a power of two (m = (2^64-1)/n rounds), odd, short; blocks of 1, a few,
  // longer than n/2 (wrapping); replicate counts not a multiple of the 4 run side by side.
  for (std::size_t n : {2u, 3u, 64u, 257u, 1000u})
    for (std::size_t block : {0u, 1u, 3u, 17u, 600u})
      for (int reps : {2, 5, 8, 11}) {
        const std::vector<double> x = ar1(n, 0.8, n + block);
        const BootstrapResult fast = block_bootstrap(x, 42 + reps, reps, block);
        const BootstrapResult ref = reference_bootstrap(x, 42 + reps, reps, block);
        SCOPED_TRACE("n " + std::to_string(n) + " block " + std::to_string(block) + " reps " + std::to_string(reps));
        EXPECT_EQ(fast.block, ref.block);
        EXPECT_TRUE(fast.resampled);
        expect_close(fast.mean, ref.mean);
        expect_close(fast.sd, ref.sd);
        expect_close(fast.skewness, ref.skewness, 1e-7);
        expect_close(fast.kurtosis, ref.kurtosis, 1e-7);
      }
}

TEST(StatsBootstrapSpeedFix, PrefixSumsKeepTheirDigitsOnALongOffsetSeries) {
  // A million samples far from zero (mean 2.5e3, sd ~2): the replicates' power sums are prefix
  // differences, and their cancellation must not reach the printed digits.
  std::vector<double> x = ar1(1000000, 0.99, 11);
  for (double& v : x) v += 2500;
  const BootstrapResult fast = block_bootstrap(x, 5, 8, 400);
  const BootstrapResult ref = reference_bootstrap(x, 5, 8, 400);
  EXPECT_EQ(fast.blocks, 2500u);
  expect_close(fast.mean, ref.mean, 1e-9);
  expect_close(fast.sd, ref.sd, 1e-8);
  expect_close(fast.skewness, ref.skewness, 1e-6);
  expect_close(fast.kurtosis, ref.kurtosis, 1e-6);
}

TEST(StatsBootstrapLimit, NormalDataGivesTheClosedFormStandardErrors) {
  // Independent N(mu, s^2) samples, blocks of one: se(mean) = s/sqrt(n), se(sd) = s/sqrt(2n),
  // se(skewness) = sqrt(6/n), se(kurtosis) = sqrt(24/n) to leading order.
  const std::size_t n = 400000;
  std::mt19937_64 gen(3);
  std::normal_distribution<double> z(7.0, 2.0);
  std::vector<double> x(n);
  for (double& v : x) v = z(gen);
  const BootstrapResult r = block_bootstrap(x, 1, 500, 1);
  ASSERT_FALSE(r.resampled);
  EXPECT_EQ(r.blocks, n);
  const double z975 = normal_quantile(0.975), nn = static_cast<double>(n);
  EXPECT_NEAR(width(r.mean) / (2 * z975 * 2.0 / std::sqrt(nn)), 1.0, 0.01);
  EXPECT_NEAR(width(r.sd) / (2 * z975 * 2.0 / std::sqrt(2 * nn)), 1.0, 0.02);
  EXPECT_NEAR(width(r.skewness) / (2 * z975 * std::sqrt(6 / nn)), 1.0, 0.03);
  EXPECT_NEAR(width(r.kurtosis) / (2 * z975 * std::sqrt(24 / nn)), 1.0, 0.05);
  const Moments m = moments(x);
  EXPECT_NEAR(0.5 * (r.mean.lo + r.mean.hi), m.mean, 1e-12);
  EXPECT_NEAR(0.5 * (r.kurtosis.lo + r.kurtosis.hi), m.kurtosis, 1e-12);
}

TEST(StatsBootstrapLimit, AgreesWithTheResampledIntervalItReplaces) {
  // The same series and blocks both ways (max_blocks forces each): a skewed independent series
  // with blocks of one, and a correlated one (AR(1), tau = 3) with blocks of 10, both 20000 blocks
  // long, the order where the limit takes over. 4000 replicates put the
  // percentile endpoints' Monte Carlo error near 2 % of the width.
  std::mt19937_64 gen(9);
  std::exponential_distribution<double> e(0.5);
  std::vector<double> iid(20000);
  for (double& v : iid) v = e(gen);
  for (const auto& [x, block] : {std::pair{iid, std::size_t{1}}, std::pair{ar1(200000, 0.5, 4), std::size_t{10}}}) {
    const BootstrapResult drawn = block_bootstrap(x, 17, 4000, block, 0.95, std::size_t(-1));
    const BootstrapResult limit = block_bootstrap(x, 17, 4000, block, 0.95, 0);
    ASSERT_TRUE(drawn.resampled);
    ASSERT_FALSE(limit.resampled);
    EXPECT_EQ(drawn.block, limit.block);
    SCOPED_TRACE("n " + std::to_string(x.size()) + " block " + std::to_string(drawn.block));
    for (const auto& [d, l] : {std::pair{drawn.mean, limit.mean}, {drawn.sd, limit.sd},
                               {drawn.skewness, limit.skewness}, {drawn.kurtosis, limit.kurtosis}}) {
      SCOPED_TRACE("drawn [" + std::to_string(d.lo) + ", " + std::to_string(d.hi) + "] limit [" +
                   std::to_string(l.lo) + ", " + std::to_string(l.hi) + "]");
      EXPECT_NEAR(width(l) / width(d), 1.0, 0.08);
      EXPECT_NEAR(0.5 * (l.lo + l.hi), 0.5 * (d.lo + d.hi), 0.1 * width(d));
    }
  }
}

TEST(StatsBootstrapSpeedFix, CorrelatedIntervalsSameAsEachFunction) {
  for (double phi : {-0.5, 0.0, 0.9, 0.99}) {
    const std::vector<double> x = ar1(3000, phi, 7);
    const CorrelatedIntervals c = correlated_intervals(x);
    EXPECT_EQ(c.tau, integrated_autocorrelation_time(x));
    EXPECT_EQ(c.n_eff, effective_sample_size(x));
    expect_same(c.mean_ci_ess, mean_ci_ess(x));
    expect_same(c.sd_ci_ess, sd_ci_ess(x));
    EXPECT_EQ(c.block, automatic_block_length(x));
  }
  const std::vector<double> flat(50, 1.25);
  const CorrelatedIntervals c = correlated_intervals(flat);
  EXPECT_EQ(c.tau, integrated_autocorrelation_time(flat));
  EXPECT_EQ(c.block, automatic_block_length(flat));
}

}  // namespace
