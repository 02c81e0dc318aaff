#include "stats/entropy.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace millsim::stats {
namespace {

struct Range {
  double lo, hi;
};

Range sample_range(const std::vector<double>& x) {
  if (x.empty()) throw std::invalid_argument("stats::entropy: empty sample");
  const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  if (!std::isfinite(*mn) || !std::isfinite(*mx)) throw std::invalid_argument("stats::entropy: non-finite sample");
  return {*mn, *mx};
}

double entropy_in(const std::vector<double>& x, std::size_t bins, Range r) {
  if (bins == 0) throw std::invalid_argument("stats::entropy: bins must be > 0");
  if (x.empty()) throw std::invalid_argument("stats::entropy: empty sample");
  if (!(r.hi > r.lo) || !std::isfinite(r.lo) || !std::isfinite(r.hi))
    throw std::invalid_argument("stats::entropy: empty bin range (constant sample?)");
  std::vector<std::size_t> count(bins, 0);
  const double scale = static_cast<double>(bins) / (r.hi - r.lo);
  for (double v : x) {
    if (!(v >= r.lo && v <= r.hi)) throw std::invalid_argument("stats::entropy: sample outside the bin range");
    const std::size_t k = static_cast<std::size_t>((v - r.lo) * scale);
    ++count[std::min(k, bins - 1)];
  }
  const double n = static_cast<double>(x.size());
  double s = 0;
  for (std::size_t c : count)
    if (c > 0) {
      const double p = static_cast<double>(c) / n;
      s -= p * std::log(p);
    }
  return s;
}

EntropyFit fit_curve(const std::vector<double>& x, const std::vector<std::size_t>& bins, Range r) {
  EntropyFit f;
  std::vector<double> t, y;
  for (std::size_t b : bins) {
    EntropyPoint p;
    p.bins = b;
    p.entropy = entropy_in(x, b, r);
    p.differential = p.entropy + std::log((r.hi - r.lo) / static_cast<double>(b));
    f.curve.push_back(p);
    t.push_back(static_cast<double>(b));
    y.push_back(p.entropy);
  }
  f.coeffs = quadratic_fit(t, y);
  const auto [tmin, tmax] = std::minmax_element(t.begin(), t.end());
  std::ostringstream note;
  note << "quadratic fit of S_N/k over N in [" << *tmin << ", " << *tmax << "], n = " << x.size() << ": ";
  if (f.coeffs[2] < 0) {
    f.bins_at_max = -f.coeffs[1] / (2 * f.coeffs[2]);
    f.max_entropy = f.coeffs[0] - f.coeffs[1] * f.coeffs[1] / (4 * f.coeffs[2]);
    f.extrapolated = f.bins_at_max < *tmin || f.bins_at_max > *tmax;
    note << "maximum S/k = " << f.max_entropy << " at N = " << f.bins_at_max
         << (f.extrapolated ? " (outside the fitted N: extrapolated)" : "") << ". ";
  } else {
    f.bins_at_max = f.max_entropy = std::numeric_limits<double>::quiet_NaN();
    note << "the fit opens upward, no maximum (S_N/k still rising: more samples or more bins needed). ";
  }
  note << "Thesis 5.2: the maximal estimate is extrapolated and has a significant error; a larger data "
          "set, allowing larger N, reduces it. The turnover is set by n = " << x.size()
       << " (S_N/k <= ln n = " << std::log(static_cast<double>(x.size()))
       << ") and by the bin range: compare only equal n and equal ranges.";
  f.note = note.str();
  return f;
}

}  // namespace

double histogram_entropy(const std::vector<double>& x, std::size_t bins) { return entropy_in(x, bins, sample_range(x)); }

double histogram_entropy(const std::vector<double>& x, std::size_t bins, double lo, double hi) {
  return entropy_in(x, bins, {lo, hi});
}

EntropyFit entropy_vs_bins(const std::vector<double>& x, const std::vector<std::size_t>& bins) {
  return fit_curve(x, bins, sample_range(x));
}

EntropyFit entropy_vs_bins(const std::vector<double>& x, const std::vector<std::size_t>& bins, double lo, double hi) {
  return fit_curve(x, bins, {lo, hi});
}

std::array<double, 3> quadratic_fit(const std::vector<double>& t, const std::vector<double>& y) {
  if (t.size() != y.size()) throw std::invalid_argument("stats::quadratic_fit: t and y differ in length");
  std::vector<double> distinct(t);
  std::sort(distinct.begin(), distinct.end());
  if (std::unique(distinct.begin(), distinct.end()) - distinct.begin() < 3)
    throw std::invalid_argument("stats::quadratic_fit: need at least 3 distinct abscissae");
  // Fit in s = (t - mid) / half: bin numbers up to thousands make the raw [1, N, N^2] columns span
  // six orders of magnitude, which QR tolerates but the centred basis does not even ask for.
  const double mid = 0.5 * (distinct.front() + distinct.back()), half = 0.5 * (distinct.back() - distinct.front());
  const Eigen::Index m = static_cast<Eigen::Index>(t.size());
  Eigen::MatrixXd a(m, 3);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double s = (t[i] - mid) / half;
    a(i, 0) = 1;
    a(i, 1) = s;
    a(i, 2) = s * s;
    b(i) = y[i];
  }
  const Eigen::Vector3d d = a.colPivHouseholderQr().solve(b);
  // Back to powers of t: y = d0 + d1 (t - mid)/h + d2 (t - mid)^2 / h^2.
  const double c2 = d(2) / (half * half);
  const double c1 = d(1) / half - 2 * d(2) * mid / (half * half);
  const double c0 = d(0) - d(1) * mid / half + d(2) * mid * mid / (half * half);
  return {c0, c1, c2};
}

DifferentialEntropy differential_entropy(const std::vector<double>& x, double width) {
  if (x.size() < 2) throw std::invalid_argument("stats::differential_entropy: fewer than 2 values");
  const Range r = sample_range(x);
  if (!(r.hi > r.lo)) throw std::invalid_argument("stats::differential_entropy: the sample has no spread");
  const double n = static_cast<double>(x.size());
  if (!(width > 0)) {
    std::vector<double> s = x;
    const auto at = [&](double p) {
      const std::size_t k = static_cast<std::size_t>(p * (n - 1));
      std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
      return s[k];
    };
    const double iqr = at(0.75) - at(0.25);
    // A sample with most of its mass on one value (a charge at rest) has no IQR: fall back to the range.
    width = iqr > 0 ? 2 * iqr * std::cbrt(1 / n) : (r.hi - r.lo) / std::max(1.0, std::ceil(std::cbrt(n)));
  }
  DifferentialEntropy d;
  d.width = width;
  const double span = (r.hi - r.lo) / width;
  if (span > 1e8) throw std::invalid_argument("stats::differential_entropy: bin width too small for the sample's range");
  d.bins = static_cast<std::size_t>(span) + 1;
  std::vector<std::size_t> count(d.bins, 0);
  for (double v : x) ++count[std::min(d.bins - 1, static_cast<std::size_t>((v - r.lo) / width))];
  double h = 0;
  std::size_t occupied = 0;
  for (std::size_t c : count)
    if (c > 0) {
      const double p = static_cast<double>(c) / n;
      h -= p * std::log(p / width);
      ++occupied;
    }
  d.h = h + (static_cast<double>(occupied) - 1) / (2 * n);
  return d;
}

}  // namespace millsim::stats
