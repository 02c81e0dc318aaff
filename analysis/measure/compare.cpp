#include "measure/compare.hpp"

#include <cmath>

#include "core/error.hpp"
#include "stats/distributions.hpp"

namespace millsim::measure {

const char* const kMoments[8][2] = {{"E_p", "mean"}, {"E_p", "sd"}, {"E_k", "mean"}, {"E_k", "sd"},
                              {"E_r", "mean"}, {"E_r", "sd"}, {"p_W_per_kg", "mean"}, {"p_W_per_kg", "sd"}};

namespace {

struct Side {
  double value;
  double lo, hi;        // the interval used for decisions
  bool correlated;      // whether it accounts for correlated samples
  nlohmann::json thesis_ci, correlated_ci;
};

Side side(const nlohmann::json& s, const std::string& q, const std::string& name) {
  Side r;
  if (!s.contains(q) || !s.contains(q + "_ci95")) throw InputError(name + ": missing " + q + " or " + q + "_ci95");
  r.value = s[q].get<double>();
  r.thesis_ci = s[q + "_ci95"];
  r.correlated = s.contains("correlated");
  r.correlated_ci = r.correlated ? s["correlated"][q + "_ci95"] : nlohmann::json();
  const nlohmann::json& use = r.correlated ? r.correlated_ci : r.thesis_ci;
  r.lo = use[0].get<double>();
  r.hi = use[1].get<double>();
  return r;
}

}  // namespace

nlohmann::json compare_pair(const measure::MeasureSet& A, const measure::MeasureSet& B) {
  nlohmann::json out;
  for (const auto& mq : kMoments) {
    const std::string key = std::string(mq[0]) + "." + mq[1];
    const Side a = side(A.summary[mq[0]], mq[1], A.label + ": " + mq[0]);
    const Side b = side(B.summary[mq[0]], mq[1], B.label + ": " + mq[0]);
    const double sa = (a.hi - a.lo) / (2 * 1.959964), sb = (b.hi - b.lo) / (2 * 1.959964);
    nlohmann::json e;
    e["a"] = {{"value", a.value}, {"ci95", a.thesis_ci}};
    e["b"] = {{"value", b.value}, {"ci95", b.thesis_ci}};
    if (a.correlated) e["a"]["ci95_correlated"] = a.correlated_ci;
    if (b.correlated) e["b"]["ci95_correlated"] = b.correlated_ci;
    e["overlap"] = a.lo <= b.hi && b.lo <= a.hi;
    e["decided_on"] = std::string(a.correlated ? "correlated" : "independent") + " / " +
                      (b.correlated ? "correlated" : "independent");
    e["standardized_difference"] = (a.value - b.value) / std::sqrt(sa * sa + sb * sb);
    out[key] = e;
  }
  for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"}) {
    nlohmann::json d;
    if (A.samples.count(k) && B.samples.count(k)) {
      const auto ks = stats::ks_two_sample(A.samples.at(k), B.samples.at(k));
      d = {{"ks_d", ks.d}, {"ks_p", ks.p_value}, {"wasserstein", stats::wasserstein1(A.samples.at(k), B.samples.at(k))},
           {"from", "samples"}};
    } else if (A.summary[k].contains("quantiles_0_to_1_by_0.01") && B.summary[k].contains("quantiles_0_to_1_by_0.01")) {
      const auto qa = A.summary[k]["quantiles_0_to_1_by_0.01"].get<std::vector<double>>();
      const auto qb = B.summary[k]["quantiles_0_to_1_by_0.01"].get<std::vector<double>>();
      d = {{"wasserstein", stats::wasserstein1(qa, qb)}, {"from", "101 quantiles"}};
    } else {
      continue;  // a published table has no distribution
    }
    out["distance." + std::string(k)] = d;
  }
  return out;
}

int consecutive_overlaps(const nlohmann::json& c) {
  int k = 0;
  while (k < 8 && c[std::string(kMoments[k][0]) + "." + kMoments[k][1]]["overlap"].get<bool>()) ++k;
  return k;
}

}  // namespace millsim::measure
