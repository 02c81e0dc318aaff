#include "measure/summary.hpp"

#include <cmath>

#include "stats/distributions.hpp"
#include "stats/entropy.hpp"

namespace millsim::measure {

Summary summarize(const Samples& s, std::uint64_t seed) {
  Summary r;
  r.samples = &s.x;
  r.name = s.name;
  r.unit = s.unit;
  r.m = stats::moments(s.x);
  r.mean_ci = stats::mean_ci_thesis(r.m);
  r.sd_ci = stats::sd_ci_thesis(r.m);
  const stats::CorrelatedIntervals ci = stats::correlated_intervals(s.x);
  r.tau = ci.tau;
  r.n_eff = ci.n_eff;
  r.mean_ci_ess = ci.mean_ci_ess;
  r.sd_ci_ess = ci.sd_ci_ess;
  r.boot = stats::block_bootstrap(s.x, seed, 500, ci.block);
  std::vector<double> ps;
  for (int k = 0; k <= 100; ++k) ps.push_back(k / 100.0);
  r.quantiles = stats::quantiles(s.x, ps);
  return r;
}

namespace {

nlohmann::json interval(const stats::Interval& i) { return nlohmann::json::array({i.lo, i.hi}); }

nlohmann::json section(const Summary& s) {
  return {{"unit", s.unit},
          {"n", s.m.n},
          {"mean", s.m.mean},
          {"mean_ci95", interval(s.mean_ci)},
          {"sd", s.m.sd},
          {"sd_ci95", interval(s.sd_ci)},
          {"skewness", s.m.skewness},
          {"kurtosis", s.m.kurtosis},
          {"correlated",
           {{"method", "effective sample size n/tau, tau from Sokal's window"},
            {"tau_samples", s.tau},
            {"n_eff", s.n_eff},
            {"mean_ci95", interval(s.mean_ci_ess)},
            {"sd_ci95", interval(s.sd_ci_ess)}}},
          {"bootstrap",
           {{"method", s.boot.resampled ? "circular block bootstrap, 500 replicates"
                                        : "circular block bootstrap, large-sample limit (over " +
                                              std::to_string(stats::kMaxResampledBlocks) + " blocks)"},
            {"block", s.boot.block},
            {"blocks", s.boot.blocks},
            {"mean_ci95", interval(s.boot.mean)},
            {"sd_ci95", interval(s.boot.sd)},
            {"skewness_ci95", interval(s.boot.skewness)}}},
          {"quantiles_0_to_1_by_0.01", s.quantiles}};
}

// Thesis section 5.2: S_N/k against the bin number N, its quadratic fit and maximum.
nlohmann::json entropy(const std::vector<double>& x) {
  const std::vector<std::size_t> bins = {5, 10, 20, 30, 40, 60, 80, 100, 150, 200};
  try {
    const stats::EntropyFit fit = stats::entropy_vs_bins(x, bins);
    nlohmann::json curve = nlohmann::json::array();
    for (const auto& p : fit.curve) curve.push_back({p.bins, p.entropy});
    return {{"bins_and_S_N", curve},
            {"fit_c0_c1_c2", fit.coeffs},
            {"bins_at_max", std::isnan(fit.bins_at_max) ? nlohmann::json() : nlohmann::json(fit.bins_at_max)},
            {"max_entropy", std::isnan(fit.max_entropy) ? nlohmann::json() : nlohmann::json(fit.max_entropy)},
            {"extrapolated", fit.extrapolated},
            {"note", fit.note}};
  } catch (const std::exception& e) {
    return {{"error", e.what()}};
  }
}

}  // namespace

nlohmann::json to_json(const std::vector<Summary>& sums, const nlohmann::json& meta) {
  nlohmann::json j = meta;
  nlohmann::json rates, skew;
  for (const Summary& s : sums) {
    if (s.name.rfind("dE", 0) == 0) {
      rates[s.name] = section(s);
    } else {
      j[s.name] = section(s);
      if (s.name != "p_W_per_kg" && s.samples) j[s.name]["entropy"] = entropy(*s.samples);
      if (s.name != "p_W_per_kg") skew[s.name] = s.m.skewness;
    }
  }
  j["skewness"] = skew;
  j["rates_W"] = rates;
  return j;
}

}  // namespace millsim::measure
