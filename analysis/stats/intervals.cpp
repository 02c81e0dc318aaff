#include "stats/intervals.hpp"

#include <fftw3.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace millsim::stats {
namespace {

// Boost's errors become std::invalid_argument like the checks above, never a silent NaN.
using Policy = boost::math::policies::policy<boost::math::policies::domain_error<boost::math::policies::throw_on_error>,
                                             boost::math::policies::overflow_error<boost::math::policies::throw_on_error>>;

void check_probability(double p, const char* what) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument(std::string("stats::") + what + ": p must lie in (0, 1)");
}
void check_dof(double dof, const char* what) {
  if (!(dof > 0) || !std::isfinite(dof)) throw std::invalid_argument(std::string("stats::") + what + ": dof must be > 0");
}

// ---- Autocorrelation.

// One forward and one backward plan per length, kept for the process: a measure run takes the
// autocorrelation of each long series and of its squares at one length, and planning a 2e6-point
// transform (its twiddle factors) costs as much as executing it. fftw_execute_dft_* runs a plan on
// other arrays of the same alignment, which fftw_alloc_* guarantees. FFTW's planner is not
// thread-safe (execution is), hence the lock.
struct FftPlans {
  fftw_plan forward, backward;
};
// Destroys its plans at exit, so that nothing of FFTW's is left allocated (LeakSanitizer).
class PlanCache {
 public:
  ~PlanCache() {
    for (auto& [len, p] : plans_) {
      fftw_destroy_plan(p.forward);
      fftw_destroy_plan(p.backward);
    }
    fftw_cleanup();  // the planner's own tables: no plan is alive at exit
  }
  const FftPlans& get(std::size_t len) {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto it = plans_.find(len);
    if (it == plans_.end()) {
      double* a = fftw_alloc_real(len);
      fftw_complex* f = fftw_alloc_complex(len / 2 + 1);
      const int n = static_cast<int>(len);
      const FftPlans p{fftw_plan_dft_r2c_1d(n, a, f, FFTW_ESTIMATE), fftw_plan_dft_c2r_1d(n, f, a, FFTW_ESTIMATE)};
      fftw_free(f);
      fftw_free(a);
      it = plans_.emplace(len, p).first;
    }
    return it->second;
  }

 private:
  std::mutex mutex_;
  std::map<std::size_t, FftPlans> plans_;
};
const FftPlans& plans_for(std::size_t len) {
  static PlanCache cache;
  return cache.get(len);
}

// The smallest length >= n of the form 2^a 3^b 5^c 7^d, which FFTW transforms fast.
std::size_t smooth_length(std::size_t n) {
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (std::size_t f : {2, 3, 5, 7})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

// The biased autocovariance c(k) = sum (x_i - mean)(x_{i+k} - mean), k = 0..max_lag, in a[0..max_lag]
// (times the transform length, a factor rho = c(k)/c(0) divides out). Zero padding to
// n + max_lag makes those lags of the circular correlation the linear ones.
struct Autocovariance {
  double* a = nullptr;
  fftw_complex* f = nullptr;
  Autocovariance(const std::vector<double>& x, double mean, std::size_t max_lag) {
    const std::size_t n = x.size(), len = smooth_length(n + max_lag);
    const FftPlans& plans = plans_for(len);
    a = fftw_alloc_real(len);
    f = fftw_alloc_complex(len / 2 + 1);
    for (std::size_t i = 0; i < n; ++i) a[i] = x[i] - mean;
    std::fill(a + n, a + len, 0.0);
    fftw_execute_dft_r2c(plans.forward, a, f);
    for (std::size_t k = 0; k < len / 2 + 1; ++k) {
      f[k][0] = f[k][0] * f[k][0] + f[k][1] * f[k][1];
      f[k][1] = 0;
    }
    fftw_execute_dft_c2r(plans.backward, f, a);
  }
  ~Autocovariance() {
    fftw_free(f);
    fftw_free(a);
  }
  Autocovariance(const Autocovariance&) = delete;
  Autocovariance& operator=(const Autocovariance&) = delete;
};

struct Sokal {
  double tau = 1;    // 1 + 2 sum rho(k), k <= window
  double g_ratio = 0;  // G / g(0) of Politis & White: 2 sum k rho(k) / tau, same window
};

// FFT because Sokal's window reaches 5 tau, and mill series of 1e5-1e6 samples have tau of
// thousands of samples: the direct sum would be O(n tau). The window is nearly always far below
// n, so the lags are first computed up to max(1024, n/16) only (a transform of ~1.06 n points
// instead of 2 n); a window not found there is looked for again over every lag.
Sokal sokal(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 2) throw std::invalid_argument("stats: autocorrelation needs at least 2 samples");
  double mean = 0;
  for (double v : x) {
    if (!std::isfinite(v)) throw std::invalid_argument("stats: non-finite sample");
    mean += v;
  }
  mean /= static_cast<double>(n);
  constexpr double c = 5;  // Sokal's recommendation for roughly exponential decay
  for (std::size_t max_lag = std::min(n - 1, std::max<std::size_t>(1024, n / 16));; max_lag = n - 1) {
    const Autocovariance cov(x, mean, max_lag);
    Sokal s;
    const double c0 = cov.a[0];
    if (!(c0 > 0)) return s;  // a constant series: the caller treats it as uncorrelated
    double tau = 1, g = 0;
    bool closed = false;
    for (std::size_t k = 1; k <= max_lag; ++k) {
      const double rho = cov.a[k] / c0;
      tau += 2 * rho;
      g += 2 * static_cast<double>(k) * rho;
      if (static_cast<double>(k) >= c * tau) {
        closed = true;
        break;
      }
    }
    if (closed || max_lag == n - 1) {
      // Not closed over every lag: the sum to lag n - 1, a lower bound (see the header).
      s.tau = tau;
      s.g_ratio = g / tau;
      return s;
    }
  }
}

}  // namespace

double normal_cdf(double x) { return 0.5 * std::erfc(-x / M_SQRT2); }

double normal_quantile(double p) {
  check_probability(p, "normal_quantile");
  return boost::math::quantile(boost::math::normal_distribution<double, Policy>(), p);
}

double student_t_cdf(double t, double dof) {
  check_dof(dof, "student_t_cdf");
  if (std::isnan(t)) return t;
  return boost::math::cdf(boost::math::students_t_distribution<double, Policy>(dof), t);
}

double student_t_quantile(double p, double dof) {
  check_probability(p, "student_t_quantile");
  check_dof(dof, "student_t_quantile");
  return boost::math::quantile(boost::math::students_t_distribution<double, Policy>(dof), p);
}

double chi2_cdf(double x, double dof) {
  check_dof(dof, "chi2_cdf");
  if (!(x > 0)) return 0;
  return boost::math::cdf(boost::math::chi_squared_distribution<double, Policy>(dof), x);
}

double chi2_quantile(double p, double dof) {
  check_probability(p, "chi2_quantile");
  check_dof(dof, "chi2_quantile");
  return boost::math::quantile(boost::math::chi_squared_distribution<double, Policy>(dof), p);
}

Interval mean_ci(const Moments& m, double n, double level) {
  check_probability(level, "mean_ci level");
  if (!(n > 1)) throw std::invalid_argument("stats::mean_ci: sample size must exceed 1");
  // Eq. 3.19 as printed reads xbar + t_{a/2} s/sqrt(N) < mu < xbar + t_{1-a/2} s/sqrt(N) with upper-tail
  // t's (Eq. 3.20), which would put the larger bound first; the tabled intervals are centred on the
  // mean, i.e. the usual xbar -+ t s/sqrt(N), and that is what is computed.
  const double half = student_t_quantile(0.5 * (1 + level), n - 1) * m.sd / std::sqrt(n);
  return {m.mean - half, m.mean + half};
}

Interval sd_ci(const Moments& m, double n, double level) {
  check_probability(level, "sd_ci level");
  if (!(n > 1)) throw std::invalid_argument("stats::sd_ci: sample size must exceed 1");
  // Eq. 3.22 defines chi2_{a/2} by an upper tail of a/2: the lower variance bound divides by the
  // large quantile.
  const double dof = n - 1, var_sum = dof * m.sd * m.sd;
  return {std::sqrt(var_sum / chi2_quantile(0.5 * (1 + level), dof)),
          std::sqrt(var_sum / chi2_quantile(0.5 * (1 - level), dof))};
}

Interval mean_ci_thesis(const Moments& m, double level) { return mean_ci(m, static_cast<double>(m.n), level); }
Interval sd_ci_thesis(const Moments& m, double level) { return sd_ci(m, static_cast<double>(m.n), level); }

double integrated_autocorrelation_time(const std::vector<double>& x) { return sokal(x).tau; }

double effective_sample_size(const std::vector<double>& x) {
  return static_cast<double>(x.size()) / std::max(1.0, integrated_autocorrelation_time(x));
}

Interval mean_ci_ess(const std::vector<double>& x, double level) {
  return mean_ci(moments(x), effective_sample_size(x), level);
}

Interval sd_ci_ess(const std::vector<double>& x, double level) {
  const Moments m = moments(x);
  std::vector<double> sq(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) sq[i] = (x[i] - m.mean) * (x[i] - m.mean);
  return sd_ci(m, effective_sample_size(sq), level);
}

std::size_t automatic_block_length(const std::vector<double>& x) {
  const Sokal s = sokal(x);
  const double n = static_cast<double>(x.size());
  const double cap = std::max(1.0, std::floor(std::min(3 * std::sqrt(n), n / 3)));
  if (!(s.g_ratio > 0)) return 1;  // no positive correlation: single samples are the right blocks
  const double b = std::cbrt(1.5 * s.g_ratio * s.g_ratio * n);
  return static_cast<std::size_t>(std::clamp(std::ceil(b), 1.0, cap));
}

CorrelatedIntervals correlated_intervals(const std::vector<double>& x, double level) {
  // The same numbers as integrated_autocorrelation_time, effective_sample_size, mean_ci_ess,
  // sd_ci_ess and automatic_block_length, from one autocorrelation of x and one of (x - mean)^2
  // instead of four and one: the FFTs are most of their cost on long series.
  const Sokal s = sokal(x);
  const Moments m = moments(x);
  const double n = static_cast<double>(x.size());
  CorrelatedIntervals r;
  r.tau = s.tau;
  r.n_eff = n / std::max(1.0, s.tau);
  r.mean_ci_ess = mean_ci(m, r.n_eff, level);
  std::vector<double> sq(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) sq[i] = (x[i] - m.mean) * (x[i] - m.mean);
  r.sd_ci_ess = sd_ci(m, n / std::max(1.0, integrated_autocorrelation_time(sq)), level);
  const double cap = std::max(1.0, std::floor(std::min(3 * std::sqrt(n), n / 3)));
  r.block = !(s.g_ratio > 0) ? 1
                             : static_cast<std::size_t>(
                                   std::clamp(std::ceil(std::cbrt(1.5 * s.g_ratio * s.g_ratio * n)), 1.0, cap));
  return r;
}

}  // namespace millsim::stats
