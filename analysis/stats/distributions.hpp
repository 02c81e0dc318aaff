// Comparing whole distributions, not only their moments (thesis section 3.5.4: equal means and sds
// do not make equal distributions, Fig. 5-7): empirical CDFs and quantiles, the two-sample
// Kolmogorov-Smirnov statistic, and the 1-Wasserstein distance.
#pragma once

#include <cstddef>
#include <vector>

namespace millsim::stats {

// Empirical CDF F_n(x) = #{x_i <= x} / n, sorted once so repeated evaluation is O(log n).
class EmpiricalCdf {
 public:
  // Throws std::invalid_argument for an empty sample or any non-finite value.
  explicit EmpiricalCdf(std::vector<double> sample);
  double operator()(double x) const;
  // Type-7 quantile (Hyndman & Fan; R's and NumPy's default): linear between order statistics,
  // h = (n-1) p, Q = x_(floor h) + (h - floor h)(x_(floor h + 1) - x_(floor h)), 0-based. p in [0, 1].
  double quantile(double p) const;
  const std::vector<double>& sorted() const { return x_; }
  std::size_t size() const { return x_.size(); }

 private:
  std::vector<double> x_;
};

// Type-7 quantile of an already sorted, non-empty sample (no checks on the order).
double quantile_sorted(const std::vector<double>& sorted, double p);
// Type-7 quantile of any sample (copies and sorts).
double quantile(std::vector<double> sample, double p);
// Type-7 quantiles of a sample at each p, the same numbers as quantile_sorted on the sorted sample,
// by selecting only the order statistics they need (nth_element, divide and conquer): O(n log k)
// for k quantiles instead of a full sort.
std::vector<double> quantiles(std::vector<double> sample, const std::vector<double>& ps);

struct KsResult {
  double d = 0;        // sup_x |F_a(x) - F_b(x)|
  double p_value = 1;  // asymptotic: Q_KS(sqrt(n m / (n + m)) D), no small-sample correction
};
KsResult ks_two_sample(const std::vector<double>& a, const std::vector<double>& b);

// Kolmogorov distribution's survival function Q(lambda) = 2 sum_{j>=1} (-1)^{j-1} exp(-2 j^2 lambda^2)
// (the Jacobi-theta form of P(K <= lambda) is used for small lambda, where this series converges slowly).
double kolmogorov_survival(double lambda);

// W1 = integral |F_a(x) - F_b(x)| dx, exact for the two step functions. Same unit as the samples:
// for energies it reads as "how many joules the distributions are apart".
double wasserstein1(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace millsim::stats
