// The fast block bootstrap and the one-pass correlated intervals (issue 14 item 9) give bit for bit
// what the straightforward code gives: a resample built sample by sample with x[(start + j) % n],
// the draw reduced with %, stats::moments on it, and one autocorrelation per function.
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
        expect_same(fast.mean, ref.mean);
        expect_same(fast.sd, ref.sd);
        expect_same(fast.skewness, ref.skewness);
        expect_same(fast.kurtosis, ref.kurtosis);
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
