#include "stats/moments.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace millsim::stats {

CentralMoments central_moments(const std::vector<double>& x, double mean) {
  double s2 = 0, s3 = 0, s4 = 0;
  for (double v : x) {
    const double d = v - mean, d2 = d * d;
    s2 += d2;
    s3 += d2 * d;
    s4 += d2 * d2;
  }
  const double n = static_cast<double>(x.size());
  return {s2, s2 / n, s3 / n, s4 / n};
}

Moments moments(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument("stats::moments: need at least 2 samples");
  // Two passes: energies have means far from zero relative to their spread (E_p ~ 2.4 J, sd 1.5 J,
  // long series), and the one-pass sum-of-squares formula loses digits to cancellation there.
  double sum = 0;
  for (double v : x) {
    if (!std::isfinite(v)) throw std::invalid_argument("stats::moments: non-finite sample");
    sum += v;
  }
  const double mean = sum / static_cast<double>(n);
  const auto [s2, m2, m3, m4] = central_moments(x, mean);
  const double nn = static_cast<double>(n);
  Moments m;
  m.n = n;
  m.mean = mean;
  m.sd = std::sqrt(s2 / (nn - 1));
  if (m2 > 0) {
    m.skewness = m3 / std::pow(m2, 1.5);
    m.kurtosis = m4 / (m2 * m2);
  } else {
    m.skewness = m.kurtosis = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}

}  // namespace millsim::stats
