// Sample moments of a measurand (thesis section 3.5.2, Eq. 3.11-3.16; skewness Eq. 5.13).
#pragma once

#include <cstddef>
#include <vector>

namespace millsim::stats {

// Estimators (x_bar = sample mean, m_k = (1/n) sum (x_i - x_bar)^k, the thesis's Eq. 3.12/3.13):
//   sd       = sqrt(n/(n-1) m2)     the thesis's s (Eq. 3.16): its Eq. 3.19/3.21 intervals need the
//                                   n-1 form, so that is what is stored;
//   skewness = g1 = m3 / m2^(3/2)   plug-in estimate of Eq. 5.13, no small-sample correction
//                                   (the thesis's Table 5-2 series are thousands of samples long);
//   kurtosis = b2 = m4 / m2^2       NOT excess: a normal distribution gives 3.
// A constant sample has sd = 0 and skewness = kurtosis = NaN (0/0): there is no shape to report.
struct Moments {
  std::size_t n = 0;
  double mean = 0, sd = 0, skewness = 0, kurtosis = 0;
};

// Throws std::invalid_argument for n < 2 or any non-finite value.
Moments moments(const std::vector<double>& x);

// m_k = (1/n) sum (x_i - mean)^k, k = 2..4, about a given mean (moments' second pass), and the
// sum s2 that m2 is s2 / n of; no checks.
struct CentralMoments {
  double s2 = 0, m2 = 0, m3 = 0, m4 = 0;
};
CentralMoments central_moments(const std::vector<double>& x, double mean);

}  // namespace millsim::stats
