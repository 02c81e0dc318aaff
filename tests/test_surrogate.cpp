// GP surrogate and expected improvement (sweep/surrogate): EI's closed form, interpolation of a
// smooth function, the fitted nugget against known noise, a Branin search against random search
// with the same budget, determinism, and the box / min_dist rules of propose_batch.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "sweep/surrogate.hpp"

namespace millsim::sweep {
namespace {

// Variates from mt19937_64's raw bits: the std distributions differ between standard libraries.
double uniform01(std::mt19937_64& g) { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; }
double normal(std::mt19937_64& g) {
  const double u = uniform01(g), v = uniform01(g);
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}

// Branin on [0,1]^2 (x1 = 15u - 5, x2 = 15v): three global minima of 0.397887.
double branin(const Eigen::VectorXd& u) {
  const double x1 = 15 * u(0) - 5, x2 = 15 * u(1);
  const double a = x2 - 5.1 / (4 * M_PI * M_PI) * x1 * x1 + 5 / M_PI * x1 - 6;
  return a * a + 10 * (1 - 1 / (8 * M_PI)) * std::cos(x1) + 10;
}

double max_norm(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(SurrogateEi, ClosedFormAndZeroSdLimit) {
  // Independent of the library: E[max(b - f, 0)] = (b - m) Phi(z) + s phi(z), z = (b - m) / s.
  auto reference = [](double m, double s, double b) {
    const double z = (b - m) / s;
    return (b - m) * 0.5 * std::erfc(-z / std::sqrt(2.0)) + s * std::exp(-z * z / 2) / std::sqrt(2 * M_PI);
  };
  EXPECT_NEAR(expected_improvement(1.0, 0.5, 0.8), reference(1.0, 0.5, 0.8), 1e-15);
  EXPECT_NEAR(expected_improvement(1.0, 0.5, 0.8), 0.1152194, 1e-7);  // -0.2 Phi(-0.4) + 0.5 phi(0.4)
  EXPECT_NEAR(expected_improvement(0.2, 0.3, 0.8), reference(0.2, 0.3, 0.8), 1e-15);
  EXPECT_NEAR(expected_improvement(0.0, 1.0, 0.0), 1 / std::sqrt(2 * M_PI), 1e-15);
  for (double sd : {1e-3, 1e-6, 1e-9}) {
    EXPECT_NEAR(expected_improvement(0.5, sd, 0.8), 0.3, 1e-12);
    EXPECT_NEAR(expected_improvement(1.0, sd, 0.8), 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(expected_improvement(0.5, 0.0, 0.8), 0.3);
  EXPECT_EQ(expected_improvement(1.0, 0.0, 0.8), 0.0);
}

TEST(SurrogateFit, InterpolatesSmoothFunction) {
  const int n = 8;
  Eigen::MatrixXd X(n, 1);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) X(i, 0) = (i + 0.5) / n, y(i) = std::sin(6 * X(i, 0));
  const GpFit fit = fit_gp(X, y, {}, 1);
  EXPECT_LT(fit.nugget, 1e-4);
  double sd_train = 0;
  for (int i = 0; i < n; ++i) {
    const Prediction p = predict(fit, X.row(i).transpose());
    EXPECT_NEAR(p.mean, y(i), 1e-3) << "x = " << X(i, 0);
    sd_train = std::max(sd_train, p.sd);
  }
  EXPECT_LT(sd_train, 5e-3);
  for (double x : {0.25, 0.5, 0.6, 0.75}) {
    const Prediction p = predict(fit, Eigen::VectorXd::Constant(1, x));
    EXPECT_NEAR(p.mean, std::sin(6 * x), 0.05) << "x = " << x;
  }
  // Midway between points, then as far again from data at the edge: sd grows with the distance.
  const double sd_mid = predict(fit, Eigen::VectorXd::Constant(1, 0.5)).sd;
  const double sd_edge = predict(fit, Eigen::VectorXd::Constant(1, 1.0)).sd;
  EXPECT_GT(sd_mid, 10 * sd_train);
  EXPECT_GT(sd_edge, sd_mid);
}

TEST(SurrogateFit, NuggetMatchesNoise) {
  const int n = 30;
  const double noise = 0.05;
  std::mt19937_64 g(2024);
  Eigen::MatrixXd X(n, 1);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    X(i, 0) = (i + uniform01(g)) / n;
    y(i) = (X(i, 0) - 0.3) * (X(i, 0) - 0.3) + noise * normal(g);
  }
  const GpFit fit = fit_gp(X, y, {}, 3);
  const double nugget_y = fit.nugget * fit.y_sd * fit.y_sd;
  std::printf("fitted noise variance %.5f (true %.5f)\n", nugget_y, noise * noise);
  EXPECT_GT(nugget_y, noise * noise / 2);
  EXPECT_LT(nugget_y, noise * noise * 2);
  const Prediction p = predict(fit, Eigen::VectorXd::Constant(1, 0.3));
  EXPECT_NEAR(p.mean, 0.0, 0.03);
  EXPECT_LT(p.sd, noise);  // 30 runs pin the mean better than one run

  // A wild run with its large known variance must not drag the mean: noise-aware, point by point.
  Eigen::MatrixXd X2(n + 1, 1);
  Eigen::VectorXd y2(n + 1), s2 = Eigen::VectorXd::Constant(n + 1, std::nan(""));
  X2 << X, 0.3;
  y2 << y, 5.0;
  s2(n) = 100.0;
  const GpFit fit2 = fit_gp(X2, y2, s2, 3);
  EXPECT_NEAR(predict(fit2, Eigen::VectorXd::Constant(1, 0.3)).mean, 0.0, 0.03);
}

TEST(SurrogateSearch, BraninBeatsRandomSearch) {
  const int budget = 40, n0 = 8;
  const std::uint64_t seed = 11;
  double f_max = 0;
  for (int i = 0; i <= 300; ++i)
    for (int j = 0; j <= 300; ++j) f_max = std::max(f_max, branin(Eigen::Vector2d(i / 300.0, j / 300.0)));
  const double f_min = 0.397887, range = f_max - f_min;

  Eigen::MatrixXd X(n0, 2);
  Eigen::VectorXd y(n0);
  boost::random::sobol sobol(2);
  for (int i = 0; i < n0; ++i) {
    for (int k = 0; k < 2; ++k) X(i, k) = static_cast<double>(sobol()) * 0x1.0p-64;
    y(i) = branin(X.row(i).transpose());
  }
  while (X.rows() < budget) {
    const GpFit fit = fit_gp(X, y, {}, seed);
    const int q = std::min<int>(2, budget - static_cast<int>(X.rows()));
    const std::vector<Eigen::VectorXd> batch = propose_batch(fit, q, seed + X.rows());
    ASSERT_FALSE(batch.empty());
    for (const Eigen::VectorXd& x : batch) {
      const Eigen::Index n = X.rows();
      X.conservativeResize(n + 1, Eigen::NoChange);
      y.conservativeResize(n + 1);
      X.row(n) = x.transpose();
      y(n) = branin(x);
    }
  }
  const double gp_gap = y.minCoeff() - f_min;

  std::mt19937_64 g(seed);
  double random_best = INFINITY;
  for (int i = 0; i < budget; ++i) {
    const double u = uniform01(g), v = uniform01(g);
    random_best = std::min(random_best, branin(Eigen::Vector2d(u, v)));
  }
  const double random_gap = random_best - f_min;
  std::printf("Branin, %d runs: GP best - min = %.4g, random best - min = %.4g (range %.4g)\n", budget,
              gp_gap, random_gap, range);
  EXPECT_EQ(X.rows(), budget);
  EXPECT_LT(gp_gap, 0.01 * range);
  EXPECT_GT(random_gap, gp_gap);
}

GpFit quadratic_fit(int n, int d, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  Eigen::MatrixXd X(n, d);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) X(i, k) = uniform01(g);
    y(i) = (X.row(i).array() - 0.4).square().sum() + 0.01 * normal(g);
  }
  return fit_gp(X, y, Eigen::VectorXd::Constant(n, 1e-4), seed);
}

TEST(SurrogateSearch, DeterministicForSeed) {
  const GpFit a = quadratic_fit(15, 3, 5), b = quadratic_fit(15, 3, 5);
  EXPECT_EQ(a.length_scales, b.length_scales);
  EXPECT_EQ(a.nugget, b.nugget);
  const std::vector<Eigen::VectorXd> p1 = propose_batch(a, 3, 42), p2 = propose_batch(a, 3, 42);
  ASSERT_EQ(p1.size(), 3u);
  ASSERT_EQ(p2.size(), 3u);
  for (std::size_t i = 0; i < p1.size(); ++i) EXPECT_EQ(p1[i], p2[i]) << "point " << i;
}

TEST(SurrogateSearch, RespectsBoxAndMinDist) {
  const GpFit fit = quadratic_fit(20, 2, 9);
  const double min_dist = 0.08;
  const std::vector<Eigen::VectorXd> batch = propose_batch(fit, 5, 1, min_dist);
  ASSERT_EQ(batch.size(), 5u);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    EXPECT_TRUE((batch[i].array() >= 0).all() && (batch[i].array() <= 1).all());
    for (Eigen::Index j = 0; j < fit.X.rows(); ++j)
      EXPECT_GE(max_norm(batch[i], fit.X.row(j).transpose()), min_dist);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(max_norm(batch[i], batch[j]), min_dist);
  }
  // Observations 0.3 apart with min_dist 0.25 leave no room in [0,1]: nothing rather than a violation.
  Eigen::MatrixXd X(3, 1);
  X << 0.2, 0.5, 0.8;
  const GpFit full = fit_gp(X, Eigen::Vector3d(1.0, 0.0, 1.0), {}, 1);
  EXPECT_TRUE(propose_batch(full, 2, 1, 0.25).empty());
}

TEST(SurrogateFit, SixtyRunsInFiveDimensionsIsFast) {
  std::mt19937_64 g(77);
  const int n = 60, d = 5;
  Eigen::MatrixXd X(n, d);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) X(i, k) = uniform01(g);
    y(i) = std::sin(3 * X(i, 0)) + (X.row(i).array() - 0.5).square().sum() + 0.02 * normal(g);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const GpFit fit = fit_gp(X, y, {}, 1);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<Eigen::VectorXd> batch = propose_batch(fit, 4, 1);
  const double sp = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::printf("fit_gp n=%d d=%d: %.3f s; propose_batch q=4: %.3f s\n", n, d, s, sp);
  EXPECT_EQ(batch.size(), 4u);
  EXPECT_LT(s, 5.0);  // loose: a guard against a runaway optimiser, not a benchmark
}

}  // namespace
}  // namespace millsim::sweep
