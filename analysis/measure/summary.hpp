#pragma once
// Moments of a measurand with both kinds of interval: the thesis's (Eq. 3.19,
// 3.21: samples taken as independent) and correlation-aware ones (effective sample
// size from the integrated autocorrelation time; a circular block bootstrap).
// Decisions (overlap in `compare`) use the effective-sample-size intervals.
#include <nlohmann/json.hpp>

#include "measure/measurands.hpp"
#include "stats/intervals.hpp"
#include "stats/moments.hpp"

namespace millsim::measure {

struct Summary {
  std::string name, unit;
  stats::Moments m;
  double tau = 1, n_eff = 0;                   // samples; tau in samples
  stats::Interval mean_ci, sd_ci;              // thesis, independent samples
  stats::Interval mean_ci_ess, sd_ci_ess;      // effective sample size
  stats::BootstrapResult boot;                 // block bootstrap
  std::vector<double> quantiles;               // at 0, 0.01, ..., 1
  const std::vector<double>* samples = nullptr; // the measurand's samples (for the entropy), not owned
};

Summary summarize(const Samples& s, std::uint64_t seed);

// The JSON of `millsim measure`: sections E_p, E_k, E_r, p_W_per_kg shaped like
// data/thesis/thesis-data.json (mean, mean_ci95, sd, sd_ci95), plus
// skewness, kurtosis and the correlation-aware intervals under their own keys,
// and rates_W for the dE/dt.
nlohmann::json to_json(const std::vector<Summary>& sums, const nlohmann::json& meta);

}  // namespace millsim::measure
