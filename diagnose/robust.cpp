#include "diagnose/robust.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "diagnose/fit.hpp"
#include "stats/distributions.hpp"

namespace millsim::diagnose {

namespace {

double median(std::vector<double> v) { return stats::quantile(std::move(v), 0.5); }

}  // namespace

std::map<std::string, int> reject_library_outliers(Groups& g) {
  std::set<std::string> names;
  for (const auto& grp : g.runs)
    for (const auto& r : grp)
      for (const auto& [k, v] : r) names.insert(k);
  std::map<std::string, int> replaced;
  for (const auto& n : names) {
    std::vector<double> med(g.runs.size(), NAN);
    std::vector<double> dev;
    for (std::size_t k = 0; k < g.runs.size(); ++k) {
      std::vector<double> v;
      for (const auto& r : g.runs[k])
        if (auto it = r.find(n); it != r.end() && std::isfinite(it->second)) v.push_back(it->second);
      if (v.empty()) continue;
      med[k] = median(v);
      if (v.size() < 3) continue;
      for (double x : v) dev.push_back(std::abs(x - med[k]));
    }
    if (dev.size() < 5) continue;
    const double s = 1.4826 * median(dev);
    if (!(s > 0)) continue;
    for (std::size_t k = 0; k < g.runs.size(); ++k)
      for (auto& r : g.runs[k]) {
        auto it = r.find(n);
        if (it == r.end() || !std::isfinite(it->second)) continue;
        if (std::abs(it->second - med[k]) > kLibraryReject * s) {
          it->second = med[k];
          ++replaced[n];
        }
      }
  }
  return replaced;
}

SlowNoise under_piece_rule(const SlowNoise& slow, const NoiseModel& nm) {
  SlowNoise out = slow;
  if (slow.per_piece.size() != slow.runs.size()) return out;
  for (std::size_t r = 0; r < slow.runs.size(); ++r)
    for (std::size_t j = 0; j < nm.names.size(); ++j) {
      std::vector<double> v;
      for (const auto& p : slow.per_piece[r])
        if (auto it = p.find(nm.names[j]); it != p.end()) v.push_back(it->second);
      if (v.size() == slow.per_piece[r].size() && !v.empty() && out.runs[r].count(nm.names[j]))
        out.runs[r][nm.names[j]] = piece_mean(v, nm.sd[static_cast<int>(j)]).value;
    }
  return out;
}

PieceMean piece_mean(const std::vector<double>& pieces, double sd) {
  PieceMean p;
  const bool judge = pieces.size() >= 4 && std::isfinite(sd) && sd > 0;
  const double m = judge ? median(pieces) : 0;
  double sum = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (!judge || std::abs(pieces[i] - m) <= kPieceReject * sd) {
      sum += pieces[i];
      p.used.push_back(static_cast<int>(i));
    }
  p.value = sum / static_cast<double>(p.used.size());
  return p;
}

}  // namespace millsim::diagnose
