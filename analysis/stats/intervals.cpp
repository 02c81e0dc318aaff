#include "stats/intervals.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "stats/distributions.hpp"

namespace millsim::stats {
namespace {

constexpr double kEps = 4 * std::numeric_limits<double>::epsilon();
constexpr double kTiny = 1e-300;

void check_probability(double p, const char* what) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument(std::string("stats::") + what + ": p must lie in (0, 1)");
}
void check_dof(double dof, const char* what) {
  if (!(dof > 0) || !std::isfinite(dof)) throw std::invalid_argument(std::string("stats::") + what + ": dof must be > 0");
}

// ---- Regularized incomplete beta and gamma (continued fractions, modified Lentz). The tails are
// returned directly rather than as 1 - cdf, so a 2.5 % tail keeps all its digits.

double beta_cf(double a, double b, double x) {
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEps) break;
  }
  return h;
}

// I_x(a, b), given x and y = 1 - x separately (the caller often knows y without cancellation).
double ibeta(double a, double b, double x, double y) {
  if (x <= 0) return 0;
  if (y <= 0) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log(y));
  if (x < (a + 1) / (a + b + 2)) return front * beta_cf(a, b, x) / a;
  return 1 - front * beta_cf(b, a, y) / b;
}

// Lower P(a, x) and upper Q(a, x) regularized incomplete gamma.
struct GammaPQ {
  double p, q;
};
GammaPQ igamma(double a, double x) {
  if (x <= 0) return {0, 1};
  const double front = std::exp(-x + a * std::log(x) - std::lgamma(a));
  if (x < a + 1) {  // series converges fast here
    double ap = a, del = 1 / a, sum = del;
    for (int i = 0; i < 100000 && std::fabs(del) > std::fabs(sum) * kEps; ++i) {
      ap += 1;
      del *= x / ap;
      sum += del;
    }
    const double p = sum * front;
    return {p, 1 - p};
  }
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i <= 100000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEps) break;
  }
  const double q = front * h;
  return {1 - q, q};
}

// Root of an increasing f bracketed by [lo, hi]: Newton from x, bisection whenever Newton leaves the
// bracket, so convergence never depends on the starting guess being good.
template <class F, class D>
double increasing_root(F f, D df, double x, double lo, double hi) {
  for (int i = 0; i < 300; ++i) {
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx == 0) return x;
    (fx < 0 ? lo : hi) = x;
    const double slope = df(x);
    double next = slope > 0 ? x - fx / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 1e-15 * std::fabs(next) || hi - lo <= 1e-15 * std::fabs(hi)) return next;
    x = next;
  }
  return x;
}

double student_t_pdf(double t, double dof) {
  return std::exp(std::lgamma(0.5 * (dof + 1)) - std::lgamma(0.5 * dof) - 0.5 * std::log(dof * M_PI) -
                  0.5 * (dof + 1) * std::log1p(t * t / dof));
}
// P(T > t) for t >= 0.
double student_t_upper(double t, double dof) {
  const double t2 = t * t;
  return 0.5 * ibeta(0.5 * dof, 0.5, dof / (dof + t2), t2 / (dof + t2));
}

double chi2_pdf(double x, double dof) {
  if (x <= 0) return 0;
  const double k = 0.5 * dof;
  return std::exp((k - 1) * std::log(x) - 0.5 * x - k * std::log(2.0) - std::lgamma(k));
}

// ---- Autocorrelation.

// In-place radix-2 FFT (size a power of two); twiddles from one table, not a running product,
// so long series do not accumulate phase error.
void fft(std::vector<std::complex<double>>& a, bool inverse) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  std::vector<std::complex<double>> root(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) root[k] = std::polar(1.0, (inverse ? 2 : -2) * M_PI * k / n);
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t stride = n / len;
    for (std::size_t i = 0; i < n; i += len)
      for (std::size_t j = 0; j < len / 2; ++j) {
        const std::complex<double> u = a[i + j], v = a[i + j + len / 2] * root[j * stride];
        a[i + j] = u + v;
        a[i + j + len / 2] = u - v;
      }
  }
}

// rho(k), k = 0..n-1, from the biased autocovariance (1/n) sum (x_i - mean)(x_{i+k} - mean).
// FFT because Sokal's window reaches 5 tau, and mill series of 1e5-1e6 samples have tau of
// thousands of samples: the direct sum would be O(n tau).
std::vector<double> autocorrelation(const std::vector<double>& x) {
  const std::size_t n = x.size();
  double mean = 0;
  for (double v : x) {
    if (!std::isfinite(v)) throw std::invalid_argument("stats: non-finite sample");
    mean += v;
  }
  mean /= static_cast<double>(n);
  std::size_t len = 1;
  while (len < 2 * n) len <<= 1;  // zero padding to >= 2n makes the circular correlation linear
  std::vector<std::complex<double>> a(len);
  for (std::size_t i = 0; i < n; ++i) a[i] = x[i] - mean;
  fft(a, false);
  for (auto& c : a) c = std::norm(c);
  fft(a, true);
  std::vector<double> rho(n, 0.0);
  const double c0 = a[0].real();
  if (!(c0 > 0)) return rho;  // constant series: caller treats it as uncorrelated
  for (std::size_t k = 0; k < n; ++k) rho[k] = a[k].real() / c0;
  return rho;
}

struct Sokal {
  double tau = 1;    // 1 + 2 sum rho(k), k <= window
  double g_ratio = 0;  // G / g(0) of Politis & White: 2 sum k rho(k) / tau, same window
};

Sokal sokal(const std::vector<double>& x) {
  if (x.size() < 2) throw std::invalid_argument("stats: autocorrelation needs at least 2 samples");
  const std::vector<double> rho = autocorrelation(x);
  Sokal s;
  if (rho[0] == 0) return s;
  constexpr double c = 5;  // Sokal's recommendation for roughly exponential decay
  double tau = 1, g = 0;
  for (std::size_t k = 1; k < rho.size(); ++k) {
    tau += 2 * rho[k];
    g += 2 * static_cast<double>(k) * rho[k];
    if (static_cast<double>(k) >= c * tau) break;
  }
  s.tau = tau;
  s.g_ratio = g / tau;
  return s;
}

// Unbiased integer in [0, n) from the generator's raw output: std::uniform_int_distribution is
// implementation-defined, which would break "same seed, same interval" across standard libraries.
// r % n by a multiply instead of a 64-bit division (the division was a tenth of `measure` on long
// lab files, one draw per sample and replicate): q = floor(r m / 2^64) with m = floor((2^64-1)/n)
// is q_true or q_true - 1 (r m / 2^64 > r/n - 1 since m > 2^64/n - 1 and r < 2^64), so one
// conditional subtraction gives r % n exactly.
class IndexDraw {
 public:
  explicit IndexDraw(std::size_t n)
      : n_(n),
        limit_(std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n),
        m_(std::numeric_limits<std::uint64_t>::max() / n) {}
  std::uint64_t mod(std::uint64_t r) const {
    const std::uint64_t q = static_cast<std::uint64_t>((static_cast<unsigned __int128>(r) * m_) >> 64);
    std::uint64_t rem = r - q * n_;
    if (rem >= n_) rem -= n_;
    return rem;
  }
  std::size_t operator()(std::mt19937_64& gen) const {
    std::uint64_t r;
    do r = gen();
    while (r >= limit_);
    return static_cast<std::size_t>(mod(r));
  }

 private:
  std::uint64_t n_, limit_, m_;
};

Interval percentile_interval(std::vector<double> v, double level) {
  // A resample can come out constant (short series, long blocks); its skewness is NaN and has no rank.
  v.erase(std::remove_if(v.begin(), v.end(), [](double d) { return !std::isfinite(d); }), v.end());
  if (v.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::sort(v.begin(), v.end());
  return {quantile_sorted(v, 0.5 * (1 - level)), quantile_sorted(v, 0.5 * (1 + level))};
}

}  // namespace

double normal_cdf(double x) { return 0.5 * std::erfc(-x / M_SQRT2); }

double normal_quantile(double p) {
  check_probability(p, "normal_quantile");
  // Acklam's rational approximation (relative error ~1e-9), then Halley steps on erfc to full precision.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  constexpr double plow = 0.02425;
  double x;
  if (p < plow || p > 1 - plow) {
    const double q = std::sqrt(-2 * std::log(p < plow ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - plow) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  for (int i = 0; i < 2; ++i) {
    // Work in the smaller tail so the residual is not a difference of two numbers near 1.
    const double e = p < 0.5 ? normal_cdf(x) - p : (1 - p) - normal_cdf(-x);
    const double u = e * std::sqrt(2 * M_PI) * std::exp(0.5 * x * x);
    x -= u / (1 + 0.5 * x * u);
  }
  return x;
}

double student_t_cdf(double t, double dof) {
  check_dof(dof, "student_t_cdf");
  if (std::isnan(t)) return t;
  return t >= 0 ? 1 - student_t_upper(t, dof) : student_t_upper(-t, dof);
}

double student_t_quantile(double p, double dof) {
  check_probability(p, "student_t_quantile");
  check_dof(dof, "student_t_quantile");
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  const double tail = 1 - p;
  // Cornish-Fisher expansion in 1/dof: the start for Newton (poor near dof ~ 1, which the bracket
  // absorbs), and the answer itself for large dof, where lgamma(dof/2) ~ 1e9 would cost the
  // incomplete beta's prefactor more digits than the expansion's O(dof^-4) error.
  const double z = normal_quantile(p), z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2;
  const double t0 = z + (z3 + z) / (4 * dof) + (5 * z5 + 16 * z3 + 3 * z) / (96 * dof * dof) +
                    (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * dof * dof * dof);
  if (dof > 1e5) return t0;
  double hi = std::max(2 * t0, 1.0);
  while (student_t_upper(hi, dof) > tail) hi *= 2;
  return increasing_root([&](double t) { return tail - student_t_upper(t, dof); },
                         [&](double t) { return student_t_pdf(t, dof); }, t0, 0.0, hi);
}

double chi2_cdf(double x, double dof) {
  check_dof(dof, "chi2_cdf");
  return igamma(0.5 * dof, 0.5 * x).p;
}

double chi2_quantile(double p, double dof) {
  check_probability(p, "chi2_quantile");
  check_dof(dof, "chi2_quantile");
  // Wilson-Hilferty start: (X/k)^(1/3) is nearly normal with mean 1 - 2/(9k), variance 2/(9k).
  const double z = normal_quantile(p), v = 2 / (9 * dof);
  const double w = 1 - v + z * std::sqrt(v);
  const double x0 = w > 0 ? dof * w * w * w : 0.5 * dof * std::pow(p, 2 / dof);
  const auto f = [&](double x) {
    const GammaPQ g = igamma(0.5 * dof, 0.5 * x);
    return p < 0.5 ? g.p - p : (1 - p) - g.q;
  };
  double hi = 2 * std::max(x0, dof);
  while (f(hi) < 0) hi *= 2;
  return increasing_root(f, [&](double x) { return chi2_pdf(x, dof); }, x0, 0.0, hi);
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

namespace {

// Moments of replicates rep0 .. rep0 + kLanes - 1 of the circular block bootstrap, without building
// the resamples: replicate g's sample i is xx[start[g][i / block] + i % block], xx being x followed by
// its first `block` samples (so no modulo). Each lane adds its own samples in sample order, the same
// two passes and the same operations as stats::moments, so every replicate's moments are bit for bit
// those of moments(resample); the lanes only run side by side (independent dependency chains, SIMD).
constexpr int kLanes = 4;

typedef double Pair __attribute__((vector_size(2 * sizeof(double))));

void replicate_moments(const std::vector<double>& xx, std::size_t n, std::size_t block,
                       const std::size_t* const* starts, Moments* out) {
  // Two SSE pairs rather than one 4-wide vector: baseline x86-64 has no 4-wide registers, and GCC
  // keeps a 4-wide generic vector on the stack.
  const std::size_t blocks = (n + block - 1) / block;
  Pair sa = {0, 0}, sb = {0, 0};
  for (std::size_t q = 0; q < blocks; ++q) {
    const std::size_t len = std::min(block, n - q * block);
    const double *p0 = &xx[starts[0][q]], *p1 = &xx[starts[1][q]], *p2 = &xx[starts[2][q]], *p3 = &xx[starts[3][q]];
    for (std::size_t j = 0; j < len; ++j) {
      const Pair va = {p0[j], p1[j]}, vb = {p2[j], p3[j]};
      sa += va;
      sb += vb;
    }
  }
  const double nn = static_cast<double>(n);
  const Pair ma = sa / nn, mb = sb / nn;
  Pair a2 = {0, 0}, a3 = a2, a4 = a2, b2 = a2, b3 = a2, b4 = a2;
  for (std::size_t q = 0; q < blocks; ++q) {
    const std::size_t len = std::min(block, n - q * block);
    const double *p0 = &xx[starts[0][q]], *p1 = &xx[starts[1][q]], *p2 = &xx[starts[2][q]], *p3 = &xx[starts[3][q]];
    for (std::size_t j = 0; j < len; ++j) {
      const Pair va = {p0[j], p1[j]}, vb = {p2[j], p3[j]};
      const Pair da = va - ma, da2 = da * da, db = vb - mb, db2 = db * db;
      a2 += da2;
      a3 += da2 * da;
      a4 += da2 * da2;
      b2 += db2;
      b3 += db2 * db;
      b4 += db2 * db2;
    }
  }
  const double mean[kLanes] = {ma[0], ma[1], mb[0], mb[1]};
  const double s2[kLanes] = {a2[0], a2[1], b2[0], b2[1]}, s3[kLanes] = {a3[0], a3[1], b3[0], b3[1]},
               s4[kLanes] = {a4[0], a4[1], b4[0], b4[1]};
  for (int g = 0; g < kLanes; ++g) {
    const double m2 = s2[g] / nn, m3 = s3[g] / nn, m4 = s4[g] / nn;
    Moments& m = out[g];
    m.n = n;
    m.mean = mean[g];
    m.sd = std::sqrt(s2[g] / (nn - 1));
    if (m2 > 0) {
      m.skewness = m3 / std::pow(m2, 1.5);
      m.kurtosis = m4 / (m2 * m2);
    } else {
      m.skewness = m.kurtosis = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

}  // namespace

BootstrapResult block_bootstrap(const std::vector<double>& x, std::uint64_t seed, int replicates,
                                std::size_t block, double level) {
  check_probability(level, "block_bootstrap level");
  if (replicates < 2) throw std::invalid_argument("stats::block_bootstrap: need at least 2 replicates");
  const Moments whole = moments(x);  // validates n >= 2 and finiteness
  const std::size_t n = whole.n;
  BootstrapResult r;
  r.block = block == 0 ? automatic_block_length(x) : std::min(block, n);
  const std::size_t b = r.block, blocks = (n + b - 1) / b;
  std::mt19937_64 gen(seed);
  const IndexDraw draw_index(n);
  std::vector<std::size_t> start(static_cast<std::size_t>(kLanes) * blocks);
  std::vector<double> xx(n + b);
  std::copy(x.begin(), x.end(), xx.begin());
  std::copy(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(b), xx.begin() + static_cast<std::ptrdiff_t>(n));

  std::vector<double> mean(replicates), sd(replicates), skew(replicates), kurt(replicates);
  for (int rep0 = 0; rep0 < replicates; rep0 += kLanes) {
    // The block starts of this group's replicates, drawn in the order a replicate-by-replicate
    // resampling draws them. A short last group repeats its last replicate; the copy is dropped.
    const int here = std::min(kLanes, replicates - rep0);
    for (std::size_t k = 0; k < static_cast<std::size_t>(here) * blocks; ++k) start[k] = draw_index(gen);
    const std::size_t* starts[kLanes];
    for (int g = 0; g < kLanes; ++g) starts[g] = &start[static_cast<std::size_t>(std::min(g, here - 1)) * blocks];
    Moments m[kLanes];
    replicate_moments(xx, n, b, starts, m);
    for (int g = 0; g < kLanes && rep0 + g < replicates; ++g) {
      mean[rep0 + g] = m[g].mean;
      sd[rep0 + g] = m[g].sd;
      skew[rep0 + g] = m[g].skewness;
      kurt[rep0 + g] = m[g].kurtosis;
    }
  }
  r.mean = percentile_interval(std::move(mean), level);
  r.sd = percentile_interval(std::move(sd), level);
  r.skewness = percentile_interval(std::move(skew), level);
  r.kurtosis = percentile_interval(std::move(kurt), level);
  return r;
}

}  // namespace millsim::stats
