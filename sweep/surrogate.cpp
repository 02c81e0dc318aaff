#include "sweep/surrogate.hpp"

#include <nlopt.h>

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace millsim::sweep {
namespace {

const double kSqrt5 = std::sqrt(5.0);
const double kLogLsMin = std::log(0.01), kLogLsMax = std::log(10.0);
const double kLogS2Min = std::log(1e-2), kLogS2Max = std::log(1e2);
const double kLogNugMin = std::log(1e-6), kLogNugMax = std::log(1.0);

// From the raw bits: std::uniform_real_distribution is not pinned by the standard.
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// Matern 5/2 between the rows of A and B; loops rather than |a|^2 + |b|^2 - 2ab, which loses the
// small distances that decide interpolation. lower_only (A = B) fills what LLT reads, half the exps
// of the likelihood's inner loop.
Eigen::MatrixXd kernel(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXd& ls,
                       double s2, bool lower_only = false) {
  const Eigen::VectorXd inv = ls.cwiseInverse();
  Eigen::MatrixXd K(A.rows(), B.rows());
  if (lower_only) K.setZero();
  for (Eigen::Index j = 0; j < B.rows(); ++j)
    for (Eigen::Index i = lower_only ? j : 0; i < A.rows(); ++i) {
      double r2 = 0;
      for (Eigen::Index k = 0; k < A.cols(); ++k) {
        const double t = (A(i, k) - B(j, k)) * inv(k);
        r2 += t * t;
      }
      const double r = std::sqrt(r2);
      K(i, j) = s2 * (1 + kSqrt5 * r + 5.0 / 3.0 * r2) * std::exp(-kSqrt5 * r);
    }
  return K;
}

// Factorises K + diag for the fit's hyperparameters and fills alpha and the likelihood; with
// estimate_mean the constant mean is its GLS estimate, else the believer's fixed one. Jitter only
// where rounding makes K indefinite (the nugget's floor keeps that rare).
bool condition(GpFit& f, bool estimate_mean) {
  const Eigen::Index n = f.X.rows();
  Eigen::MatrixXd K = kernel(f.X, f.X, f.length_scales, f.signal_var, true);
  K.diagonal().array() += f.known_var.array() + f.nugget;
  bool ok = false;
  for (double jitter : {0.0, 1e-10, 1e-8, 1e-6, 1e-4}) {
    if (jitter > 0) K.diagonal().array() += jitter * f.signal_var;
    f.llt.compute(K);
    if (f.llt.info() == Eigen::Success) {
      ok = true;
      break;
    }
  }
  if (!ok) return false;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd k1 = f.llt.solve(ones), ky = f.llt.solve(f.y);
  if (estimate_mean) f.mean = ky.sum() / k1.sum();
  f.alpha = ky - f.mean * k1;
  const Eigen::VectorXd r = f.y.array() - f.mean;
  const double logdet = 2 * f.llt.matrixLLT().diagonal().array().log().sum();
  f.log_likelihood = -0.5 * (r.dot(f.alpha) + logdet + n * std::log(2 * M_PI));
  return std::isfinite(f.log_likelihood);
}

void set_theta(GpFit& f, const double* t) {
  const Eigen::Index d = f.X.cols();
  for (Eigen::Index k = 0; k < d; ++k) f.length_scales(k) = std::exp(t[k]);
  f.signal_var = std::exp(t[d]);
  f.nugget = std::exp(t[d + 1]);
}

double lml_objective(unsigned, const double* t, double*, void* data) {
  GpFit& f = *static_cast<GpFit*>(data);
  set_theta(f, t);
  // A finite floor: BOBYQA's quadratic models break on infinities.
  return condition(f, true) ? f.log_likelihood : -1e10;
}

// Standardised posterior mean and latent sd at the rows of C.
void predict_std(const GpFit& f, const Eigen::MatrixXd& C, Eigen::VectorXd& mu, Eigen::VectorXd& sd) {
  const Eigen::MatrixXd Ks = kernel(f.X, C, f.length_scales, f.signal_var);
  mu = (Ks.transpose() * f.alpha).array() + f.mean;
  const Eigen::MatrixXd V = f.llt.matrixL().solve(Ks);
  sd = (f.signal_var - V.colwise().squaredNorm().array()).max(0.0).sqrt();
}

double max_norm_gap(const Eigen::MatrixXd& X, const Eigen::VectorXd& x) {
  double gap = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < X.rows(); ++i) gap = std::min(gap, (X.row(i).transpose() - x).cwiseAbs().maxCoeff());
  return gap;
}

struct EiTarget {
  const GpFit* fit;
  double best, min_dist;
  double operator()(const Eigen::VectorXd& x) const {
    // Zero rather than a penalty: a point too close is as useless as one with no improvement.
    if (max_norm_gap(fit->X, x) < min_dist) return 0;
    Eigen::VectorXd mu, sd;
    predict_std(*fit, x.transpose(), mu, sd);
    return expected_improvement(mu(0), sd(0), best);
  }
};

double ei_objective(unsigned d, const double* x, double*, void* data) {
  return (*static_cast<const EiTarget*>(data))(Eigen::Map<const Eigen::VectorXd>(x, d));
}

}  // namespace

GpFit fit_gp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_var,
             std::uint64_t seed) {
  const Eigen::Index n = X.rows(), d = X.cols();
  if (n == 0 || d == 0 || y.size() != n || (noise_var.size() != 0 && noise_var.size() != n))
    throw std::invalid_argument("fit_gp: X must be n x d (n, d > 0), y and noise_var (if given) of size n");
  if (!X.allFinite() || !y.allFinite()) throw std::invalid_argument("fit_gp: X and y must be finite");
  GpFit f;
  f.X = X;
  f.y_mean = y.mean();
  const double sd = std::sqrt((y.array() - f.y_mean).square().mean());
  // A constant y (or one point) has no scale; 1 keeps the nugget's bounds meaningful in y units.
  f.y_sd = sd > 1e-12 * std::max(1.0, std::abs(f.y_mean)) ? sd : 1.0;
  f.y = (y.array() - f.y_mean) / f.y_sd;
  f.known_var = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < noise_var.size(); ++i)
    if (noise_var(i) >= 0 && std::isfinite(noise_var(i))) f.known_var(i) = noise_var(i) / (f.y_sd * f.y_sd);
  f.length_scales = Eigen::VectorXd::Constant(d, 1.0);

  const unsigned m = static_cast<unsigned>(d + 2);
  std::vector<double> lo(m, kLogLsMin), hi(m, kLogLsMax);
  lo[d] = kLogS2Min, hi[d] = kLogS2Max, lo[d + 1] = kLogNugMin, hi[d + 1] = kLogNugMax;
  // Deterministic starts cover smooth/rough and clean/noisy; the seeded ones guard against ARD
  // optima the isotropic starts do not reach.
  std::vector<std::vector<double>> starts;
  for (double ls : {0.2, 1.0})
    for (double nug : {1e-4, 1e-1}) {
      std::vector<double> t(m, std::log(ls));
      t[d] = 0, t[d + 1] = std::log(nug);
      starts.push_back(t);
    }
  std::mt19937_64 g(seed);
  for (int s = 0; s < 2; ++s) {
    std::vector<double> t(m);
    for (Eigen::Index k = 0; k < d; ++k) t[k] = std::log(0.05) + uniform01(g) * std::log(2 / 0.05);
    t[d] = std::log(0.5) + uniform01(g) * std::log(4.0);
    t[d + 1] = std::log(1e-5) + uniform01(g) * std::log(0.3 / 1e-5);
    starts.push_back(t);
  }

  GpFit scratch = f;
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, m);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_max_objective(opt, lml_objective, &scratch);
  nlopt_set_ftol_abs(opt, 1e-6);
  nlopt_set_xtol_abs1(opt, 1e-4);
  nlopt_set_maxeval(opt, 150 * static_cast<int>(m));
  std::vector<double> best_t = starts.front();
  double best_l = -std::numeric_limits<double>::infinity();
  for (std::vector<double>& t : starts) {
    double l = -std::numeric_limits<double>::infinity();
    if (nlopt_optimize(opt, t.data(), &l) < 0) l = lml_objective(m, t.data(), nullptr, &scratch);
    if (l > best_l) best_l = l, best_t = t;
  }
  nlopt_destroy(opt);
  set_theta(f, best_t.data());
  if (!condition(f, true)) throw std::runtime_error("fit_gp: covariance not positive definite");
  return f;
}

Prediction predict(const GpFit& fit, const Eigen::VectorXd& x) {
  Eigen::VectorXd mu, sd;
  predict_std(fit, x.transpose(), mu, sd);
  return {fit.y_mean + fit.y_sd * mu(0), fit.y_sd * sd(0)};
}

double expected_improvement(double mean, double sd, double best) {
  const double gain = best - mean;
  if (!(sd > 0)) return std::max(gain, 0.0);
  const double z = gain / sd;
  const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
  return std::max(gain * cdf + sd * pdf, 0.0);
}

std::vector<Eigen::VectorXd> propose_batch(const GpFit& fit, int q, std::uint64_t seed, double min_dist) {
  const Eigen::Index d = fit.X.cols();
  const int n_sobol = 1024, n_random = 1024, n_polish = 5;
  Eigen::MatrixXd sobol_pts(n_sobol, d);
  boost::random::sobol sobol(static_cast<std::size_t>(d));
  for (int i = 0; i < n_sobol; ++i)
    for (Eigen::Index k = 0; k < d; ++k) sobol_pts(i, k) = static_cast<double>(sobol()) * 0x1.0p-64;
  std::mt19937_64 g(seed);
  GpFit work = fit;
  std::vector<Eigen::VectorXd> chosen;

  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, static_cast<unsigned>(d));
  nlopt_set_lower_bounds1(opt, 0.0);
  nlopt_set_upper_bounds1(opt, 1.0);
  nlopt_set_initial_step1(opt, 0.02);
  nlopt_set_xtol_abs1(opt, 1e-6);
  nlopt_set_maxeval(opt, 40 * static_cast<int>(d) + 60);

  for (int pick = 0; pick < q; ++pick) {
    // Believer points count towards best too, as the rule treats them as observed.
    const Eigen::VectorXd fitted = (kernel(work.X, work.X, work.length_scales, work.signal_var) * work.alpha).array() + work.mean;
    const double best = fitted.minCoeff();
    Eigen::MatrixXd C(n_sobol + n_random, d);
    C.topRows(n_sobol) = sobol_pts;
    for (int i = 0; i < n_random; ++i)
      for (Eigen::Index k = 0; k < d; ++k) C(n_sobol + i, k) = uniform01(g);
    Eigen::VectorXd mu, sd;
    predict_std(work, C, mu, sd);
    std::vector<double> ei(C.rows(), -1.0);  // -1 marks candidates too close to use
    std::vector<int> order;
    for (Eigen::Index i = 0; i < C.rows(); ++i)
      if (max_norm_gap(work.X, C.row(i).transpose()) >= min_dist) {
        ei[i] = expected_improvement(mu(i), sd(i), best);
        order.push_back(static_cast<int>(i));
      }
    if (order.empty()) break;
    // Stable so ties go to the earlier candidate: the result must not depend on sort internals.
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ei[a] > ei[b]; });
    Eigen::VectorXd x_best = C.row(order.front()).transpose();
    double ei_best = ei[order.front()];
    if (!(ei_best > 0)) {
      // EI has underflowed everywhere (a confident model): explore where it is least sure.
      x_best = C.row(*std::max_element(order.begin(), order.end(), [&](int a, int b) { return sd(a) < sd(b); })).transpose();
    } else {
      EiTarget target{&work, best, min_dist};
      nlopt_set_max_objective(opt, ei_objective, &target);
      for (int p = 0; p < std::min<int>(n_polish, static_cast<int>(order.size())); ++p) {
        Eigen::VectorXd x = C.row(order[p]).transpose();
        double val = 0;
        if (nlopt_optimize(opt, x.data(), &val) < 0) continue;
        x = x.cwiseMax(0.0).cwiseMin(1.0);
        val = target(x);  // re-checks min_dist on the point actually returned
        if (val > ei_best) ei_best = val, x_best = x;
      }
    }
    chosen.push_back(x_best);
    Eigen::VectorXd m1, s1;
    predict_std(work, x_best.transpose(), m1, s1);
    const Eigen::Index n = work.X.rows();
    work.X.conservativeResize(n + 1, Eigen::NoChange);
    work.X.row(n) = x_best.transpose();
    work.y.conservativeResize(n + 1);
    work.y(n) = m1(0);
    work.known_var.conservativeResize(n + 1);
    work.known_var(n) = 0;
    if (!condition(work, false)) break;
  }
  nlopt_destroy(opt);
  return chosen;
}

}  // namespace millsim::sweep
