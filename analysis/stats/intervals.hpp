// Confidence intervals for the moments of a measurand: the thesis's own (Eq. 3.19, 3.21), which
// assume independent samples, and correlation-aware ones for DEM and lab time series, whose
// successive samples are far from independent (a ball's energy changes over a fraction of a turn).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "stats/moments.hpp"

namespace millsim::stats {

struct Interval {
  double lo = 0, hi = 0;
};

// ---- Distribution functions. Lower-tail convention throughout: quantile(p) = x with P(X <= x) = p,
// so chi2_quantile(0.025, 10) = 3.246973. dof may be any real > 0 (n_eff - 1 is not an integer).
double normal_cdf(double x);
double normal_quantile(double p);
double student_t_cdf(double t, double dof);
double student_t_quantile(double p, double dof);
double chi2_cdf(double x, double dof);
double chi2_quantile(double p, double dof);

// ---- Thesis intervals (independent samples, normal data), n = m.n.
// Eq. 3.19: mean +- t_{(1+level)/2, n-1} sd / sqrt(n).
Interval mean_ci_thesis(const Moments& m, double level = 0.95);
// Eq. 3.21, as a standard-deviation interval (the thesis tables sd, not variance):
// [ sd sqrt((n-1)/chi2_{(1+level)/2, n-1}), sd sqrt((n-1)/chi2_{(1-level)/2, n-1}) ].
Interval sd_ci_thesis(const Moments& m, double level = 0.95);
// The same two formulas with the sample size n (> 1, real) supplied: n_eff for correlated data.
Interval mean_ci(const Moments& m, double n, double level = 0.95);
Interval sd_ci(const Moments& m, double n, double level = 0.95);

// ---- Correlated time series.
// Integrated autocorrelation time tau = 1 + 2 sum_{k=1}^{W} rho(k), with Sokal's self-consistent
// window: W is the smallest lag with W >= 5 tau(W). rho uses the biased (1/n) autocovariance.
// A constant series returns 1. Reliable only when the series spans many tau (Sokal: n >~ 1000 tau);
// when no window satisfies the condition the sum runs to lag n-1 and the value is a lower bound.
double integrated_autocorrelation_time(const std::vector<double>& x);
// n / tau for the mean, with tau floored at 1: an estimated anti-correlation never buys more than n
// samples' worth of precision.
double effective_sample_size(const std::vector<double>& x);
// Eq. 3.19 with n -> effective_sample_size(x).
Interval mean_ci_ess(const std::vector<double>& x, double level = 0.95);
// Eq. 3.21 with n -> the effective sample size of the variance, i.e. of the series (x_i - mean)^2,
// not of x: s^2 is the mean of that series, and its correlation time differs from x's (Gaussian
// AR(1): (1+phi^2)/(1-phi^2) against (1+phi)/(1-phi)), so using x's n_eff would misstate the width.
Interval sd_ci_ess(const std::vector<double>& x, double level = 0.95);

// Circular block bootstrap (Politis & Romano 1992): each replicate joins blocks of `block` samples
// starting at uniform random positions, wrapping at the end, cut to n; intervals are the
// percentile ones (type-7 quantiles of the replicates at (1-level)/2, (1+level)/2).
//
// A replicate's moments come from prefix sums of the powers of (x - mean), two reads per block
// whatever its length. A resample of more than `max_blocks` blocks (a long, weakly correlated series:
// a million gyro rows with blocks of one) is not drawn: its percentile interval is replaced by the
// bootstrap's large-sample limit, stat +- z sd*, with sd* the bootstrap's own linearised spread
// computed exactly from the series: sd*^2 = (n/b) Var_s(B_s) / n^2, B_s the sum of the statistic's
// empirical influence over the block starting at s (circular), Var_s over all n starts
// (docs/measurands.md, Bootstrap). With that many blocks the two differ by the percentile
// interval's Monte Carlo noise and an O(1/sqrt(blocks)) asymmetry, and drawing would cost
// replicates x blocks random reads.
inline constexpr std::size_t kMaxResampledBlocks = 10000;
struct BootstrapResult {
  Interval mean, sd, skewness, kurtosis;
  std::size_t block = 0;    // the block length used
  std::size_t blocks = 0;   // blocks per resample, ceil(n / block)
  bool resampled = true;    // false: the large-sample limit above
};
// block = 0 picks automatic_block_length(x). Deterministic for a seed on every platform: the
// positions come straight from std::mt19937_64's (standardised) output, no std:: distribution.
BootstrapResult block_bootstrap(const std::vector<double>& x, std::uint64_t seed, int replicates = 1000,
                                std::size_t block = 0, double level = 0.95,
                                std::size_t max_blocks = kMaxResampledBlocks);
// Politis & White (2004, corrected 2009) MSE-optimal circular-bootstrap block length for the mean,
// b = (2 G^2 / D)^(1/3) n^(1/3), G = sum |k| R(k), D = 4/3 (sum R(k))^2, both sums over Sokal's window
// above instead of their flat-top one; clamped to [1, min(3 sqrt(n), n/3)].
std::size_t automatic_block_length(const std::vector<double>& x);

// integrated_autocorrelation_time, effective_sample_size, mean_ci_ess, sd_ci_ess and
// automatic_block_length of one series at once, identical to calling each (two autocorrelations in
// all instead of five).
struct CorrelatedIntervals {
  double tau = 1, n_eff = 0;
  Interval mean_ci_ess, sd_ci_ess;
  std::size_t block = 1;
};
CorrelatedIntervals correlated_intervals(const std::vector<double>& x, double level = 0.95);

}  // namespace millsim::stats
