// Statistics of measurands (analysis/stats): moments, the thesis's t / chi-square intervals
// (Eq. 3.19, 3.21) against its Table 4-7, correlation-aware intervals on AR(1) series with known
// correlation time, distribution distances, and the section 5.2 entropy procedure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "stats/distributions.hpp"
#include "stats/entropy.hpp"
#include "stats/intervals.hpp"
#include "stats/moments.hpp"

namespace millsim::stats {
namespace {

// Normal and uniform variates straight from mt19937_64's standardised output: std::normal_distribution
// differs between standard libraries, and these tests pin numbers.
double uniform01(std::mt19937_64& g) { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; }
double normal(std::mt19937_64& g) {
  const double u = uniform01(g), v = uniform01(g);
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}
std::vector<double> normal_sample(std::size_t n, double mean, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<double> x(n);
  for (double& v : x) v = mean + normal(g);
  return x;
}
// x_t = phi x_{t-1} + e_t, unit innovations, started in the stationary law: tau = (1+phi)/(1-phi).
std::vector<double> ar1(double phi, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<double> x(n);
  double s = normal(g) / std::sqrt(1 - phi * phi);
  for (double& v : x) {
    v = s;
    s = phi * s + normal(g);
  }
  return x;
}
double width(const Interval& i) { return i.hi - i.lo; }

// ---- Moments

TEST(StatsMoments, KnownSampleByHand) {
  // mean 5; deviations -3 -1 -1 -1 0 0 2 4: sum d^2 = 32, d^3 = 42, d^4 = 356.
  const Moments m = moments({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(m.n, 8u);
  EXPECT_DOUBLE_EQ(m.mean, 5.0);
  EXPECT_DOUBLE_EQ(m.sd, std::sqrt(32.0 / 7));           // n-1
  EXPECT_DOUBLE_EQ(m.skewness, (42.0 / 8) / 8.0);        // g1 = m3 / m2^1.5, m2 = 4
  EXPECT_DOUBLE_EQ(m.kurtosis, (356.0 / 8) / 16.0);      // b2 = m4 / m2^2 = 2.78125, not excess
}

TEST(StatsMoments, LargeOffsetKeepsDigits) {
  // A one-pass sum of squares (4e18, ulp 512) would bury a spread of +-0.5 under an offset of 1e9;
  // the values themselves are exact in double.
  const Moments m = moments({1e9 + 0.5, 1e9 - 0.5, 1e9 + 0.5, 1e9 - 0.5});
  EXPECT_DOUBLE_EQ(m.sd, 0.5 * std::sqrt(4.0 / 3));
  EXPECT_DOUBLE_EQ(m.kurtosis, 1.0);
}

TEST(StatsMoments, RejectsShortOrNonFiniteAndFlagsConstant) {
  EXPECT_THROW(moments({1.0}), std::invalid_argument);
  EXPECT_THROW(moments({1.0, NAN}), std::invalid_argument);
  EXPECT_THROW(moments({1.0, INFINITY}), std::invalid_argument);
  const Moments c = moments({3, 3, 3});
  EXPECT_EQ(c.sd, 0.0);
  EXPECT_TRUE(std::isnan(c.skewness));
}

// ---- Quantiles

TEST(StatsQuantiles, TableValues) {
  const auto rel = [](double got, double want) { return std::fabs(got / want - 1); };
  EXPECT_LT(rel(student_t_quantile(0.975, 10), 2.228138852), 1e-6);
  EXPECT_LT(rel(student_t_quantile(0.975, 1000), 1.962339), 1e-6);
  EXPECT_LT(rel(chi2_quantile(0.025, 10), 3.246973), 1e-6);
  EXPECT_LT(rel(chi2_quantile(0.975, 10), 20.483177), 1e-6);
  EXPECT_LT(rel(chi2_quantile(0.975, 1000), 1089.5309), 1e-6);
  // Closed forms: t_1 is Cauchy, t_2 has t = (2p-1)/sqrt(2p(1-p)); chi2_2 is exponential with mean 2.
  EXPECT_NEAR(student_t_quantile(0.975, 1), std::tan(M_PI * 0.475), 1e-10);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 0.95 / std::sqrt(2 * 0.975 * 0.025), 1e-11);
  EXPECT_NEAR(chi2_quantile(0.9, 2), -2 * std::log(0.1), 1e-11);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-13);
  EXPECT_DOUBLE_EQ(student_t_quantile(0.025, 10), -student_t_quantile(0.975, 10));
}

TEST(StatsQuantiles, CdfInvertsQuantileForRealDof) {
  // n_eff - 1 is not an integer: the functions must work for any real dof.
  for (double dof : {0.7, 3.3, 47.5, 5000.0})
    for (double p : {1e-6, 0.025, 0.3, 0.5, 0.9, 0.975, 1 - 1e-6}) {
      EXPECT_NEAR(student_t_cdf(student_t_quantile(p, dof), dof), p, 1e-12 * std::max(1.0, 1 / (1 - p))) << dof;
      EXPECT_NEAR(chi2_cdf(chi2_quantile(p, dof), dof), p, 1e-12 * std::max(1.0, 1 / (1 - p))) << dof;
    }
}

// ---- The thesis's intervals against Table 4-7 (in situ, 2D configuration)

struct Row {
  double mean, mlo, mhi, sd, slo, shi;
};
constexpr Row kEp{2.3715, 2.3103, 2.4326, 1.5322, 1.4901, 1.5766};
constexpr Row kEk{0.1510, 0.1427, 0.1593, 0.2075, 0.2018, 0.2135};
constexpr double kUnit = 1e-4;  // Table 4-7 prints four decimals

// The table rounds both what went in (mean, sd) and what came out (bounds). A sample size reproduces
// a row when some mean and sd that round to the printed ones give bounds that round to the printed
// ones: Eq. 3.19 bounds are mean -+ h, so the printed midpoint and half width must be reachable;
// Eq. 3.21 bounds are sd * (f_lo, f_hi), so one sd must satisfy both bounds and its own rounding.
bool reproduces_mean(const Row& r, std::size_t n) {
  const double h = 0.5 * kUnit;
  const Interval lo = mean_ci_thesis({n, r.mean, r.sd - h, 0, 0}), hi = mean_ci_thesis({n, r.mean, r.sd + h, 0, 0});
  const double half_min = 0.5 * width(lo), half_max = 0.5 * width(hi);
  const double half = 0.5 * (r.mhi - r.mlo), mid = 0.5 * (r.mhi + r.mlo);
  return half_max >= half - h && half_min <= half + h && std::fabs(mid - r.mean) <= 2 * h;
}
bool reproduces_sd(const Row& r, std::size_t n) {
  const double h = 0.5 * kUnit;
  const Interval f = sd_ci_thesis({n, 0, 1, 0, 0});
  const double sd_min = std::max({r.sd - h, (r.slo - h) / f.lo, (r.shi - h) / f.hi});
  const double sd_max = std::min({r.sd + h, (r.slo + h) / f.lo, (r.shi + h) / f.hi});
  return sd_min <= sd_max;
}

// n from the E_p mean interval alone: width = 2 t_{0.975, n-1} sd / sqrt(n), solved by fixed point.
std::size_t n_from_ep_width() {
  double n = 1000;
  for (int i = 0; i < 50; ++i) {
    const double t = student_t_quantile(0.975, n - 1);
    n = std::pow(2 * t * kEp.sd / (kEp.mhi - kEp.mlo), 2);
  }
  return static_cast<std::size_t>(std::lround(n));
}

TEST(StatsThesis, SampleSizeFromTheEpMeanInterval) { EXPECT_EQ(n_from_ep_width(), 2414u); }

TEST(StatsThesis, Eq319And321ReproduceTable47ForEpAndEk) {
  const std::size_t n = n_from_ep_width();
  for (const Row& r : {kEp, kEk}) {
    EXPECT_TRUE(reproduces_mean(r, n)) << r.mean;
    EXPECT_TRUE(reproduces_sd(r, n)) << r.sd;
    // Direct comparison with the printed inputs: within the rounding of input and output (1 unit).
    const Interval m = mean_ci_thesis({n, r.mean, r.sd, 0, 0}), s = sd_ci_thesis({n, r.mean, r.sd, 0, 0});
    EXPECT_NEAR(m.lo, r.mlo, kUnit);
    EXPECT_NEAR(m.hi, r.mhi, kUnit);
    EXPECT_NEAR(s.lo, r.slo, kUnit);
    EXPECT_NEAR(s.hi, r.shi, kUnit);
  }
  // The check has teeth: a 1 % different n already breaks the E_p rows. (At n ~ 2400, t and z differ by
  // 0.05 %, below the table's precision: what the rows pin is n and the chi-square asymmetry.)
  EXPECT_FALSE(reproduces_sd(kEp, n * 101 / 100));
  EXPECT_FALSE(reproduces_sd(kEp, n * 99 / 100));
  EXPECT_FALSE(reproduces_mean(kEp, n * 99 / 100));
}

// ---- Correlated series

TEST(StatsAutocorrelation, WhiteNoiseHasTauOne) {
  const std::vector<double> x = normal_sample(20000, 3.0, 11);
  // Madras-Sokal error sqrt(2(2W+1)/n) tau with W ~ 5: about 0.03.
  EXPECT_NEAR(integrated_autocorrelation_time(x), 1.0, 0.1);
  EXPECT_DOUBLE_EQ(effective_sample_size(x), 20000 / std::max(1.0, integrated_autocorrelation_time(x)));
  EXPECT_DOUBLE_EQ(integrated_autocorrelation_time({2, 2, 2, 2}), 1.0);
}

TEST(StatsAutocorrelation, Ar1TauIsOnePlusPhiOverOneMinusPhi) {
  // Madras-Sokal: sd(tau)/tau ~ sqrt(2(2W+1)/n) with W = 5 tau ~ 95: 14 % at n = 2e4, so 10 % is
  // asserted at n = 2e5 (4.4 %), and the n = 2e4 series used below is held to 30 % (2 sigma).
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.9, 200000, 7)) / 19, 1.0, 0.10);
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.9, 20000, 7)) / 19, 1.0, 0.30);
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.5, 200000, 8)) / 3, 1.0, 0.05);
}

TEST(StatsAutocorrelation, Ar1EssIntervalsCoverAndWiden) {
  const std::vector<double> x = ar1(0.9, 20000, 7);
  const Moments m = moments(x);
  const Interval naive = mean_ci_thesis(m), ess = mean_ci_ess(x);
  EXPECT_LT(ess.lo, 0.0);  // the true mean
  EXPECT_GT(ess.hi, 0.0);
  const double tau = integrated_autocorrelation_time(x), n = 20000;
  // Exactly the formula with n -> n/tau ...
  EXPECT_NEAR(width(ess) / width(naive),
              std::sqrt(tau) * student_t_quantile(0.975, n / tau - 1) / student_t_quantile(0.975, n - 1), 1e-12);
  // ... and so about sqrt(19) wider than the independent-sample interval.
  EXPECT_NEAR(width(ess) / width(naive) / std::sqrt(19.0), 1.0, 0.15);
  // The variance's own correlation time, (1+phi^2)/(1-phi^2) = 9.53 for a Gaussian AR(1), sets the
  // sd interval: sqrt(9.53) = 3.09 wider than Eq. 3.21, not sqrt(19) = 4.36.
  EXPECT_NEAR(width(sd_ci_ess(x)) / width(sd_ci_thesis(m)) / std::sqrt(1.81 / 0.19), 1.0, 0.15);
}

TEST(StatsBootstrap, ReproducibleBitForBitForASeed) {
  const std::vector<double> x = ar1(0.9, 5000, 3);
  const BootstrapResult a = block_bootstrap(x, 42, 200), b = block_bootstrap(x, 42, 200), c = block_bootstrap(x, 43, 200);
  for (const auto& [p, q] : {std::pair{a.mean, b.mean}, {a.sd, b.sd}, {a.skewness, b.skewness}, {a.kurtosis, b.kurtosis}}) {
    EXPECT_EQ(p.lo, q.lo);
    EXPECT_EQ(p.hi, q.hi);
  }
  EXPECT_EQ(a.block, b.block);
  EXPECT_NE(a.mean.lo, c.mean.lo);
  EXPECT_EQ(a.block, automatic_block_length(x));
  EXPECT_EQ(block_bootstrap(x, 42, 200, 17).block, 17u);
}

TEST(StatsBootstrap, Ar1WidthsAgreeWithEss) {
  const std::vector<double> x = ar1(0.9, 20000, 7);
  const BootstrapResult r = block_bootstrap(x, 2024);
  EXPECT_GT(r.block, 19u);  // blocks must span several correlation times
  EXPECT_NEAR(width(r.mean) / width(mean_ci_ess(x)), 1.0, 0.25);
  EXPECT_NEAR(width(r.sd) / width(sd_ci_ess(x)), 1.0, 0.25);
  EXPECT_LT(r.mean.lo, 0.0);
  EXPECT_GT(r.mean.hi, 0.0);
  // Gaussian series: skewness 0 and kurtosis 3 inside their intervals.
  EXPECT_LT(r.skewness.lo, 0.0);
  EXPECT_GT(r.skewness.hi, 0.0);
  EXPECT_LT(r.kurtosis.lo, 3.0);
  EXPECT_GT(r.kurtosis.hi, 3.0);
  // Blocks of one sample destroy the correlation and fall back to the naive width.
  const BootstrapResult iid = block_bootstrap(x, 2024, 1000, 1);
  EXPECT_NEAR(width(iid.mean) / width(mean_ci_thesis(moments(x))), 1.0, 0.15);
}

// ---- Distributions

TEST(StatsDistributions, EcdfAndType7Quantiles) {
  const EmpiricalCdf f({9, 4, 2, 5, 4, 7, 4, 5});  // sorted: 2 4 4 4 5 5 7 9
  EXPECT_DOUBLE_EQ(f(1.9), 0.0);
  EXPECT_DOUBLE_EQ(f(3.9), 1.0 / 8);
  EXPECT_DOUBLE_EQ(f(4), 4.0 / 8);
  EXPECT_DOUBLE_EQ(f(9), 1.0);
  EXPECT_DOUBLE_EQ(f.quantile(0.5), 4.5);   // h = 3.5
  EXPECT_DOUBLE_EQ(f.quantile(0.9), 7.6);   // h = 6.3: 7 + 0.3 * 2
  EXPECT_DOUBLE_EQ(f.quantile(0.1), 3.4);   // h = 0.7: 2 + 0.7 * 2
  EXPECT_DOUBLE_EQ(f.quantile(0), 2.0);
  EXPECT_DOUBLE_EQ(f.quantile(1), 9.0);
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 0.25), 1.5);
  EXPECT_THROW(EmpiricalCdf({}), std::invalid_argument);
}

TEST(StatsDistributions, KolmogorovSurvival) {
  EXPECT_NEAR(kolmogorov_survival(1.3580986), 0.05, 1e-7);  // the classic 5 % critical value
  EXPECT_NEAR(kolmogorov_survival(1.0), 0.2699996716773546, 1e-12);
  EXPECT_NEAR(kolmogorov_survival(0.5), 0.9639452436648751, 1e-12);
  // The two series meet at the switch without a jump.
  EXPECT_NEAR(kolmogorov_survival(1.18 - 1e-12), kolmogorov_survival(1.18 + 1e-12), 1e-11);
}

TEST(StatsDistributions, KsHandCasesAndTies) {
  EXPECT_DOUBLE_EQ(ks_two_sample({1, 2, 3}, {1.5, 2.5, 3.5, 4.5}).d, 0.5);  // at x = 3: 1 - 1/2
  // Shared values step together: at 1, F_a = 2/3 and F_b = 1/3; stepping a's 1s first would read 2/3.
  EXPECT_DOUBLE_EQ(ks_two_sample({1, 1, 2}, {1, 2, 2}).d, 1.0 / 3);
  const std::vector<double> x = normal_sample(1000, 0, 5);
  const KsResult same = ks_two_sample(x, x);
  EXPECT_EQ(same.d, 0.0);
  EXPECT_EQ(same.p_value, 1.0);
}

TEST(StatsDistributions, KsNormalShift) {
  const std::vector<double> a = normal_sample(5000, 0.0, 101), b = normal_sample(5000, 0.5, 202);
  const KsResult r = ks_two_sample(a, b);
  EXPECT_NEAR(r.d, 2 * normal_cdf(0.25) - 1, 0.03);  // 0.1974
  EXPECT_NEAR(r.p_value, kolmogorov_survival(std::sqrt(2500.0) * r.d), 1e-300);
  EXPECT_LT(r.p_value, 1e-50);
  const KsResult null = ks_two_sample(a, normal_sample(5000, 0.0, 303));
  EXPECT_LT(null.d, 0.04);  // 5 % critical value 1.358 / sqrt(2500) = 0.027
  EXPECT_GT(null.p_value, 1e-3);
}

TEST(StatsDistributions, Wasserstein) {
  EXPECT_DOUBLE_EQ(wasserstein1({0, 1}, {0.5, 2}), 0.75);       // mean |a_(i) - b_(i)|
  EXPECT_NEAR(wasserstein1({0, 1}, {0, 0.5, 1}), 1.0 / 6, 1e-15);  // 0.5 * 1/6 + 0.5 * 1/6
  const std::vector<double> x = normal_sample(3000, 0, 9);
  std::vector<double> y(x);
  for (double& v : y) v += 0.37;
  EXPECT_NEAR(wasserstein1(x, y), 0.37, 1e-12);
  EXPECT_NEAR(wasserstein1(y, x), 0.37, 1e-12);
  EXPECT_EQ(wasserstein1(x, x), 0.0);
}

// ---- Entropy (section 5.2)

TEST(StatsEntropy, UniformSampleGivesLnK) {
  std::mt19937_64 g(77);
  std::vector<double> x(200000);
  for (double& v : x) v = uniform01(g);
  for (std::size_t k : {2u, 10u, 50u}) {
    // Plug-in bias -(k-1)/(2n) is below 1.3e-4 here; the fluctuation is smaller still.
    EXPECT_NEAR(histogram_entropy(x, k, 0, 1), std::log(static_cast<double>(k)), 5e-4) << k;
    EXPECT_NEAR(histogram_entropy(x, k), std::log(static_cast<double>(k)), 5e-4) << k;
  }
  EXPECT_THROW(histogram_entropy({1, 1, 1}, 4), std::invalid_argument);
  EXPECT_THROW(histogram_entropy({0.5, 2}, 4, 0, 1), std::invalid_argument);
}

TEST(StatsEntropy, StratifiedUniformCurveAndFit) {
  // n = 720720 is divisible by 1..16: each of N bins holds exactly n/N points, so S_N/k = ln N and the
  // bin-width-corrected value is the differential entropy of U(0, 1), 0.
  const std::size_t n = 720720;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = (static_cast<double>(i) + 0.5) / n;
  std::vector<std::size_t> bins;
  for (std::size_t b = 2; b <= 16; b += 2) bins.push_back(b);
  const EntropyFit f = entropy_vs_bins(x, bins, 0, 1);
  ASSERT_EQ(f.curve.size(), bins.size());
  for (const EntropyPoint& p : f.curve) {
    EXPECT_NEAR(p.entropy, std::log(static_cast<double>(p.bins)), 1e-12);
    EXPECT_NEAR(p.differential, 0.0, 1e-12);
  }
  // Least-squares quadratic through (N, ln N), N = 2, 4, ..., 16, solved exactly in rationals.
  EXPECT_NEAR(f.coeffs[0], 0.203711565151121, 1e-10);
  EXPECT_NEAR(f.coeffs[1], 0.31052570873576946, 1e-10);
  EXPECT_NEAR(f.coeffs[2], -0.00960510196441122, 1e-11);
  EXPECT_NEAR(f.bins_at_max, 16.16462323285728, 1e-8);
  EXPECT_NEAR(f.max_entropy, 2.713477108065967, 1e-10);
  // The vertex lies past the last N: the thesis's "extrapolated" maximum, below ln 16 = 2.77 which the
  // data already reached: the fitted maximum is a property of the fit, not of the distribution.
  EXPECT_TRUE(f.extrapolated);
  EXPECT_LT(f.max_entropy, std::log(16.0));
  EXPECT_NE(f.note.find("extrapolated"), std::string::npos);
}

TEST(StatsEntropy, DifferentialEntropyOfKnownDistributions) {
  // h = ln(b - a) for U(a, b), 1/2 ln(2 pi e s^2) for N(m, s^2), 1 - ln(lambda) for Exp(lambda):
  // in the units of x, so a sample in J/kg gives nats relative to 1 J/kg.
  std::mt19937_64 g(2026);
  const std::size_t n = 200000;
  std::normal_distribution<double> normal(3.0, 0.4);
  std::exponential_distribution<double> expo(2.5);
  std::vector<double> u(n), z(n), e(n);
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = 2 + 5 * uniform01(g);
    z[i] = normal(g);
    e[i] = expo(g);
  }
  EXPECT_NEAR(differential_entropy(u).h, std::log(5.0), 0.01);
  EXPECT_NEAR(differential_entropy(z).h, 0.5 * std::log(2 * M_PI * M_E * 0.16), 0.01);
  EXPECT_NEAR(differential_entropy(e).h, 1 - std::log(2.5), 0.01);
  // A given bin width gives the same answer while it resolves the density.
  EXPECT_NEAR(differential_entropy(z, 0.02).h, 0.5 * std::log(2 * M_PI * M_E * 0.16), 0.01);
  // Scaling x by a shifts h by ln a.
  std::vector<double> z10 = z;
  for (double& v : z10) v *= 10;
  EXPECT_NEAR(differential_entropy(z10).h - differential_entropy(z).h, std::log(10.0), 0.005);
  // The thesis's discrete S_N for comparison: it grows with N without bound; h does not.
  EXPECT_GT(histogram_entropy(z, 400) - histogram_entropy(z, 100), 1.3);
  EXPECT_THROW(differential_entropy({1.0}), std::invalid_argument);
  EXPECT_THROW(differential_entropy({2.0, 2.0, 2.0}), std::invalid_argument);
}

TEST(StatsEntropy, QuadraticFitRecoversCoefficients) {
  std::vector<double> t, y;
  for (int i = 1; i <= 400; i += 7) {
    t.push_back(i);
    y.push_back(0.7 + 0.03 * i - 1e-4 * i * i);
  }
  const auto c = quadratic_fit(t, y);
  EXPECT_NEAR(c[0], 0.7, 1e-10);
  EXPECT_NEAR(c[1], 0.03, 1e-12);
  EXPECT_NEAR(c[2], -1e-4, 1e-14);
  EXPECT_THROW(quadratic_fit({1, 1, 2}, {0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace millsim::stats
