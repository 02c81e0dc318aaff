#include "diagnose/robust.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "diagnose/fit.hpp"
#include "stats/distributions.hpp"

namespace millsim::diagnose {

namespace {

double median(std::vector<double> v) { return stats::quantile(std::move(v), 0.5); }

bool finite_at(const std::map<std::string, double>& r, const std::string& n, double* v) {
  const auto it = r.find(n);
  if (it == r.end() || !std::isfinite(it->second)) return false;
  *v = it->second;
  return true;
}

}  // namespace

LibraryOutliers drop_library_outliers(Groups& g) {
  std::set<std::string> names;
  for (const auto& grp : g.runs)
    for (const auto& r : grp)
      for (const auto& [k, v] : r) names.insert(k);
  // Judged on every measurand first, then left out: a run's leaving must not move the
  // medians the others are judged by.
  std::vector<std::vector<bool>> out(g.runs.size());
  for (std::size_t k = 0; k < g.runs.size(); ++k) out[k].assign(g.runs[k].size(), false);
  LibraryOutliers lo;
  for (const auto& n : names) {
    std::vector<double> med(g.runs.size(), NAN);
    std::vector<double> dev;
    for (std::size_t k = 0; k < g.runs.size(); ++k) {
      std::vector<double> v;
      double x;
      for (const auto& r : g.runs[k])
        if (finite_at(r, n, &x)) v.push_back(x);
      if (v.size() < 3) continue;
      med[k] = median(v);
      for (double y : v) dev.push_back(std::abs(y - med[k]));
    }
    if (dev.size() < 5) continue;
    const double s = 1.4826 * median(dev);
    if (!(s > 0)) continue;
    for (std::size_t k = 0; k < g.runs.size(); ++k) {
      if (!std::isfinite(med[k])) continue;
      for (std::size_t i = 0; i < g.runs[k].size(); ++i) {
        double x;
        if (finite_at(g.runs[k][i], n, &x) && std::abs(x - med[k]) > kLibraryReject * s) {
          out[k][i] = true;
          ++lo.by_measurand[n];
        }
      }
    }
  }
  for (std::size_t k = 0; k < g.runs.size(); ++k) {
    std::vector<std::map<std::string, double>> kept;
    for (std::size_t i = 0; i < g.runs[k].size(); ++i)
      if (!out[k][i]) kept.push_back(std::move(g.runs[k][i]));
    lo.runs += static_cast<int>(g.runs[k].size() - kept.size());
    g.runs[k] = std::move(kept);
  }
  return lo;
}

std::vector<int> regime_pieces(const std::vector<std::map<std::string, double>>& pieces, const NoiseModel& nm,
                               double sd_scale) {
  std::vector<bool> out(pieces.size(), false);
  if (pieces.size() >= 4)
    for (std::size_t j = 0; j < nm.names.size(); ++j) {
      const double sd = nm.sd[static_cast<int>(j)] * sd_scale;
      if (!(sd > 0)) continue;
      std::vector<double> v;
      double x;
      for (const auto& p : pieces)
        if (finite_at(p, nm.names[j], &x)) v.push_back(x);
      if (v.size() != pieces.size()) continue;
      const double m = median(v);
      for (std::size_t i = 0; i < pieces.size(); ++i)
        if (std::abs(v[i] - m) > kPieceReject * sd) out[i] = true;
    }
  std::vector<int> kept;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (!out[i]) kept.push_back(static_cast<int>(i));
  if (kept.empty())  // every piece beyond the line on some measurand: nothing tells the regimes apart
    for (std::size_t i = 0; i < pieces.size(); ++i) kept.push_back(static_cast<int>(i));
  return kept;
}

SlowNoise under_piece_rule(const SlowNoise& slow, const NoiseModel& nm) {
  SlowNoise out = slow;
  if (slow.per_piece.size() != slow.runs.size()) return out;
  for (std::size_t r = 0; r < slow.runs.size(); ++r) {
    const auto& pieces = slow.per_piece[r];
    const std::vector<int> kept = regime_pieces(pieces, nm);
    if (kept.size() == pieces.size()) continue;
    for (auto& [name, value] : out.runs[r]) {
      double sum = 0;
      bool all = true;
      for (int i : kept) {
        const auto it = pieces[i].find(name);
        if (it == pieces[i].end()) all = false;
        else sum += it->second;
      }
      if (all) value = sum / static_cast<double>(kept.size());
    }
  }
  return out;
}

}  // namespace millsim::diagnose
