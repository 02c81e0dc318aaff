#include "stats/distributions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace millsim::stats {
namespace {

std::vector<double> sorted_checked(std::vector<double> x, const char* what) {
  if (x.empty()) throw std::invalid_argument(std::string("stats::") + what + ": empty sample");
  for (double v : x)
    if (!std::isfinite(v)) throw std::invalid_argument(std::string("stats::") + what + ": non-finite sample");
  std::sort(x.begin(), x.end());
  return x;
}

}  // namespace

EmpiricalCdf::EmpiricalCdf(std::vector<double> sample) : x_(sorted_checked(std::move(sample), "EmpiricalCdf")) {}

double EmpiricalCdf::operator()(double x) const {
  return static_cast<double>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) / static_cast<double>(x_.size());
}

double EmpiricalCdf::quantile(double p) const { return quantile_sorted(x_, p); }

double quantile_sorted(const std::vector<double>& x, double p) {
  if (x.empty()) throw std::invalid_argument("stats::quantile: empty sample");
  if (!(p >= 0 && p <= 1)) throw std::invalid_argument("stats::quantile: p must lie in [0, 1]");
  const double h = static_cast<double>(x.size() - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}

double quantile(std::vector<double> sample, double p) {
  return quantile_sorted(sorted_checked(std::move(sample), "quantile"), p);
}

namespace {

// Puts the order statistics at positions [kb, ke) (sorted, unique, absolute: [first, last) starts
// at position `offset`) in place, as a sort would.
void select_order_statistics(double* first, double* last, const std::size_t* kb, const std::size_t* ke,
                             std::size_t offset) {
  if (kb == ke) return;
  const std::size_t* mid = kb + (ke - kb) / 2;
  double* nth = first + (*mid - offset);
  std::nth_element(first, nth, last);
  select_order_statistics(first, nth, kb, mid, offset);
  select_order_statistics(nth + 1, last, mid + 1, ke, *mid + 1);
}

}  // namespace

std::vector<double> quantiles(std::vector<double> x, const std::vector<double>& ps) {
  if (x.empty()) throw std::invalid_argument("stats::quantile: empty sample");
  for (double v : x)
    if (std::isnan(v)) throw std::invalid_argument("stats::quantiles: NaN in the sample");
  std::vector<std::size_t> need;
  for (double p : ps) {
    if (!(p >= 0 && p <= 1)) throw std::invalid_argument("stats::quantile: p must lie in [0, 1]");
    const std::size_t lo = static_cast<std::size_t>(std::floor(static_cast<double>(x.size() - 1) * p));
    need.push_back(lo);
    if (lo + 1 < x.size()) need.push_back(lo + 1);
  }
  std::sort(need.begin(), need.end());
  need.erase(std::unique(need.begin(), need.end()), need.end());
  select_order_statistics(x.data(), x.data() + x.size(), need.data(), need.data() + need.size(), 0);
  std::vector<double> q;
  q.reserve(ps.size());
  // quantile_sorted reads only positions lo and lo + 1, which are now those of the sorted sample.
  for (double p : ps) q.push_back(quantile_sorted(x, p));
  return q;
}

double kolmogorov_survival(double lambda) {
  if (!(lambda > 0)) return 1;
  if (lambda < 1.18) {
    // P(K <= l) = sqrt(2 pi)/l sum_{j>=1} exp(-(2j-1)^2 pi^2 / (8 l^2)): a handful of terms suffice here.
    const double w = -M_PI * M_PI / (8 * lambda * lambda);
    double sum = 0;
    for (int j = 1; j <= 20; ++j) sum += std::exp(w * (2 * j - 1) * (2 * j - 1));
    return 1 - std::sqrt(2 * M_PI) / lambda * sum;
  }
  double sum = 0, sign = 1;
  for (int j = 1; j <= 100; ++j, sign = -sign) {
    const double term = std::exp(-2.0 * j * j * lambda * lambda);
    sum += sign * term;
    if (term < 1e-17 * sum) break;
  }
  return std::clamp(2 * sum, 0.0, 1.0);
}

// Both statistics walk the merged order statistics once; ties across the samples are stepped over
// together, so F_a and F_b are compared only where both have taken all their jumps.
KsResult ks_two_sample(const std::vector<double>& a_in, const std::vector<double>& b_in) {
  const std::vector<double> a = sorted_checked(a_in, "ks_two_sample"), b = sorted_checked(b_in, "ks_two_sample");
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  std::size_t i = 0, j = 0;
  double d = 0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] == x) ++i;
    while (j < b.size() && b[j] == x) ++j;
    d = std::max(d, std::fabs(static_cast<double>(i) / na - static_cast<double>(j) / nb));
  }
  // Once one sample is exhausted its CDF is 1 and the other's only rises towards 1: no larger gap.
  KsResult r;
  r.d = d;
  r.p_value = kolmogorov_survival(std::sqrt(na * nb / (na + nb)) * d);
  return r;
}

double wasserstein1(const std::vector<double>& a_in, const std::vector<double>& b_in) {
  const std::vector<double> a = sorted_checked(a_in, "wasserstein1"), b = sorted_checked(b_in, "wasserstein1");
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  std::size_t i = 0, j = 0;
  double x = std::min(a[0], b[0]), w = 0;
  while (i < a.size() || j < b.size()) {
    while (i < a.size() && a[i] == x) ++i;
    while (j < b.size() && b[j] == x) ++j;
    const double next = std::min(i < a.size() ? a[i] : INFINITY, j < b.size() ? b[j] : INFINITY);
    if (!std::isfinite(next)) break;
    w += std::fabs(static_cast<double>(i) / na - static_cast<double>(j) / nb) * (next - x);
    x = next;
  }
  return w;
}

}  // namespace millsim::stats
