// Gaussian-process surrogate and expected improvement for calibrating noisy simulations with few
// runs: the objective is minimised over the unit box [0,1]^d, each run carries seed-to-seed noise
// that may differ between points (docs/sweep-format.md).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace millsim::sweep {

// A fitted GP: Matern 5/2 kernel with ARD length scales on standardised y, constant mean (its GLS
// estimate), and diagonal = fitted nugget + known per-point noise. Hyperparameters are in
// standardised units (y' = (y - y_mean) / y_sd), so they read the same whatever the objective's scale.
struct GpFit {
  Eigen::MatrixXd X;               // n x d training inputs
  Eigen::VectorXd y;               // n standardised outputs
  Eigen::VectorXd known_var;       // n known noise variances, standardised (0 where unknown)
  double y_mean = 0, y_sd = 1;     // the standardisation
  double signal_var = 1;           // kernel variance, standardised
  Eigen::VectorXd length_scales;   // d, in unit-box units
  double nugget = 1e-6;            // fitted noise variance, standardised; times y_sd^2 for y units
  double mean = 0;                 // constant mean, standardised
  double log_likelihood = 0;       // log marginal likelihood at the fit (standardised y)
  Eigen::LLT<Eigen::MatrixXd> llt; // of K + diag(nugget + known_var + jitter)
  Eigen::VectorXd alpha;           // (K + diag)^-1 (y - mean)
};

// noise_var: n known noise variances in y units, or empty; NaN or negative entries mean unknown.
// Deterministic for a given seed. Throws std::invalid_argument on empty or mis-sized input.
GpFit fit_gp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_var,
             std::uint64_t seed);

struct Prediction {
  double mean, sd;  // y units; sd of the latent function, without noise
};
Prediction predict(const GpFit& fit, const Eigen::VectorXd& x);

// Closed form for minimisation: E[max(best - f, 0)] with f ~ N(mean, sd^2).
double expected_improvement(double mean, double sd, double best);

// Up to q new points in [0,1]^d maximising EI against best = the minimum of the posterior mean at
// the observed points (the noisy y would make lucky seeds look like optima). Batches follow the
// kriging believer: each chosen point joins as a fake observation at its predicted mean, with the
// hyperparameters kept. No point lies within min_dist (max-norm) of an observed or already chosen
// one; fewer than q come back only where no such point is left. Deterministic for a given seed.
std::vector<Eigen::VectorXd> propose_batch(const GpFit& fit, int q, std::uint64_t seed,
                                           double min_dist = 1e-3);

}  // namespace millsim::sweep
