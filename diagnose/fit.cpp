#include "diagnose/fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include "core/error.hpp"
#include "diagnose/features.hpp"
#include "diagnose/robust.hpp"
#include "stats/moments.hpp"

namespace millsim::diagnose {

namespace {

Eigen::VectorXd phi(double x, int p) {
  Eigen::VectorXd v(p);
  for (int k = 0; k < p; ++k) v[k] = std::pow(x, k);
  return v;
}

double chi2_sf(double x, int dof) {
  if (dof < 1) return 1;
  if (!(x > 0)) return 1;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), x));
}

// -2 log N(d; 0, C) without the 2 pi constant; chi2 = d' C^-1 d.
double m2ll(const Eigen::VectorXd& d, const Eigen::MatrixXd& c, double* chi2) {
  const Eigen::LLT<Eigen::MatrixXd> llt(c);
  const Eigen::VectorXd w = llt.matrixL().solve(d);
  const double q = w.squaredNorm();
  double logdet = 0;
  for (int i = 0; i < c.rows(); ++i) logdet += 2 * std::log(llt.matrixL()(i, i));
  if (chi2) *chi2 = q;
  return q + logdet;
}

void holm(std::vector<Gap>& g, double alpha) {
  std::vector<std::size_t> idx(g.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return g[a].p < g[b].p; });
  for (std::size_t r = 0; r < idx.size(); ++r) {
    if (g[idx[r]].p > alpha / static_cast<double>(idx.size() - r)) break;
    g[idx[r]].significant = true;
  }
}

std::string key_of(const std::string& label, const std::vector<double>& s) {
  return label + nlohmann::json(s).dump();
}

}  // namespace

double Groups::window() const {
  std::vector<double> w = windows;
  std::sort(w.begin(), w.end());
  return w.empty() ? NAN : w[w.size() / 2];
}

std::string ModelFit::label() const {
  return effects.empty() ? "none" : joined_names(effects);
}

Eigen::VectorXd Response::at(double x) const { return coef.transpose() * phi(x, static_cast<int>(coef.rows())); }
double Response::h(double x) const {
  const Eigen::VectorXd p = phi(x, static_cast<int>(coef.rows()));
  return p.dot(a_inv * p);
}

Eigen::VectorXd Response::d(double x) const {
  return discrepancy.size() ? Eigen::VectorXd(discrepancy * (x * x)) : Eigen::VectorXd::Zero(coef.cols());
}

Groups library_groups(const std::vector<LibraryRun>& runs, const EffectsFile& fx) {
  Groups g;
  std::map<std::string, int> at;
  for (const auto& r : runs) {
    // Only the library's own seeds: a confirmation or a blind lab at a library
    // strength must not become part of the model it is judged against.
    if (r.origin != "library") continue;
    const auto own = setting_seeds(fx, r.effects, r.strengths);
    if (std::find(own.begin(), own.end(), r.seed) == own.end()) continue;
    const std::string label = r.effects.empty() ? "base" : joined_names(r.effects);
    const std::string k = key_of(label, r.strengths);
    if (!at.count(k)) {
      at[k] = static_cast<int>(g.label.size());
      g.label.push_back(label);
      g.strengths.push_back(r.strengths);
      g.runs.emplace_back();
      if (label == "base") g.base = at[k];
    }
    g.runs[at[k]].push_back(feature_map(r.measure));
    const double w = window_length(r.measure);
    if (std::isfinite(w)) g.windows.push_back(w);
  }
  if (g.base < 0) throw InputError("the library holds no finished base-scene run");
  g.outliers = drop_library_outliers(g);
  return g;
}

Eigen::VectorXd group_mean(const Groups& g, int k, const std::vector<std::string>& names) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(static_cast<int>(names.size()));
  for (const auto& r : g.runs[k])
    for (std::size_t j = 0; j < names.size(); ++j) m[j] += r.at(names[j]);
  return m / static_cast<double>(g.runs[k].size());
}

NoiseModel noise_model(const Groups& g, const std::vector<std::string>& names_in) {
  NoiseModel nm;
  const int F0 = static_cast<int>(names_in.size());
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(F0, F0);
  int dof = 0;
  // Each setting's mean over its seeds, once: the pooled scatter, the top shares and the
  // held-out calibration below all measure from it.
  std::vector<Eigen::VectorXd> group_means(g.runs.size());
  for (std::size_t k = 0; k < g.runs.size(); ++k)
    if (g.runs[k].size() >= 2) group_means[k] = group_mean(g, static_cast<int>(k), names_in);
  for (std::size_t k = 0; k < g.runs.size(); ++k) {
    if (g.runs[k].size() < 2) continue;
    const Eigen::VectorXd& m = group_means[k];
    for (const auto& r : g.runs[k]) {
      Eigen::VectorXd d(F0);
      for (int j = 0; j < F0; ++j) d[j] = r.at(names_in[j]) - m[j];
      s += d * d.transpose();
    }
    dof += static_cast<int>(g.runs[k].size()) - 1;
  }
  if (dof < 2) throw InputError("the library has fewer than 3 seed-to-seed degrees of freedom: too few seeds to diagnose");
  const Eigen::MatrixXd scatter = s;  // the sum of within-setting outer products
  s /= dof;
  // Each run's largest share of a measurand's pooled sum of squares: a measurand that
  // one run alone moves (a spectrum line that is zero but once) has no Gaussian noise
  // to speak of, and held out it would have none at all.
  std::vector<double> top_share(F0, 0.0);
  for (std::size_t k = 0; k < g.runs.size(); ++k) {
    if (g.runs[k].size() < 2) continue;
    const Eigen::VectorXd& m = group_means[k];
    for (const auto& r : g.runs[k])
      for (int j = 0; j < F0; ++j) {
        const double d = r.at(names_in[j]) - m[j];
        if (s(j, j) > 0) top_share[j] = std::max(top_share[j], d * d / (s(j, j) * dof));
      }
  }
  std::vector<int> keep;
  for (int j = 0; j < F0; ++j) {
    // A measurand that no seed moves (a gyro that never clips) carries no information about noise.
    if (s(j, j) > 1e-30 && (dof < 6 || top_share[j] < 0.5)) keep.push_back(j);
    else nm.dropped.push_back(names_in[j]);
  }
  const int F = static_cast<int>(keep.size());
  if (F == 0) throw InputError("no measurand varies between seeds in the library");
  Eigen::MatrixXd c(F, F);
  for (int a = 0; a < F; ++a)
    for (int b = 0; b < F; ++b) c(a, b) = s(keep[a], keep[b]);
  nm.sd = c.diagonal().cwiseSqrt();
  Eigen::MatrixXd r = nm.sd.asDiagonal().inverse() * c * nm.sd.asDiagonal().inverse();
  // Schaefer-Strimmer: lambda = sum var(r_ij) / sum r_ij^2 over i != j, var(r) ~ (1 - r^2)^2 / dof.
  double num = 0, den = 0;
  for (int a = 0; a < F; ++a)
    for (int b = 0; b < F; ++b)
      if (a != b) {
        num += std::pow(1 - r(a, b) * r(a, b), 2) / dof;
        den += r(a, b) * r(a, b);
      }
  nm.shrinkage = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 1.0;
  Eigen::MatrixXd rs = (1 - nm.shrinkage) * r;
  rs.diagonal().setOnes();
  nm.cov = nm.sd.asDiagonal() * rs * nm.sd.asDiagonal();
  for (int j : keep) nm.names.push_back(names_in[j]);
  nm.dof = dof;
  // The calibration: each library run held out in turn, its deviation from the mean of
  // its setting's other seeds judged against the covariance pooled without it (shrunk
  // by the same lambda). The estimated covariance's own noise inflates such lengths,
  // the more so the nearer the measurand count comes to the degrees of freedom; the
  // mean length over F is the factor, measured rather than taken from a formula that
  // knows nothing of the shrinkage.
  std::vector<std::vector<Eigen::VectorXd>> ys(g.runs.size());
  for (std::size_t k = 0; k < g.runs.size(); ++k)
    for (const auto& r : g.runs[k]) {
      Eigen::VectorXd y(F);
      for (int a = 0; a < F; ++a) y[a] = r.at(nm.names[a]);
      ys[k].push_back(y);
    }
  Eigen::MatrixXd raw(F, F);  // sum of within-setting outer products, of the kept measurands
  for (int a = 0; a < F; ++a)
    for (int b = 0; b < F; ++b) raw(a, b) = scatter(keep[a], keep[b]);
  std::vector<Eigen::VectorXd> means(g.runs.size());
  for (std::size_t k = 0; k < ys.size(); ++k) {
    if (ys[k].size() < 2) continue;
    means[k].resize(F);
    for (int a = 0; a < F; ++a) means[k][a] = group_means[k][keep[a]];
  }
  double qsum = 0;
  int held = 0;
  for (std::size_t k = 0; k < ys.size(); ++k) {
    const int n = static_cast<int>(ys[k].size());
    if (n < 2) continue;
    for (int i = 0; i < n; ++i) {
      // Without run i: its setting's scatter about the others' mean, one dof fewer.
      Eigen::VectorXd m_others = (means[k] * n - ys[k][i]) / (n - 1);
      Eigen::MatrixXd s_wo = raw;
      for (int j = 0; j < n; ++j) s_wo -= (ys[k][j] - means[k]) * (ys[k][j] - means[k]).transpose();
      for (int j = 0; j < n; ++j)
        if (j != i) s_wo += (ys[k][j] - m_others) * (ys[k][j] - m_others).transpose();
      const int dof_wo = dof - 1;
      if (dof_wo < 2) continue;
      s_wo /= dof_wo;
      // Floored at a fifth of the full estimate: a measurand left nearly still by the
      // held-out run's removal must not make its deviation look infinitely unlikely.
      Eigen::VectorXd sd = s_wo.diagonal().cwiseSqrt().cwiseMax(0.2 * nm.sd);
      Eigen::MatrixXd rr = sd.asDiagonal().inverse() * s_wo * sd.asDiagonal().inverse();
      rr *= (1 - nm.shrinkage);
      rr.diagonal().setOnes();
      const Eigen::MatrixXd c_wo = sd.asDiagonal() * rr * sd.asDiagonal() * (1.0 + 1.0 / (n - 1));
      const Eigen::VectorXd e = ys[k][i] - m_others;
      qsum += e.dot(c_wo.llt().solve(e));
      ++held;
    }
  }
  nm.held_out = held;
  if (held > 0) nm.calibration = std::max(1.0, qsum / held / F);
  return nm;
}

Response response(const Groups& g, const Effect& e, const NoiseModel& nm) {
  Response r;
  r.effect = &e;
  std::vector<Eigen::VectorXd> means;
  for (std::size_t k = 0; k < g.label.size(); ++k) {
    const bool base = static_cast<int>(k) == g.base;
    if (!base && g.label[k] != e.name) continue;
    r.x.push_back(base ? 0.0 : axis(e, g.strengths[k].at(0)));
    r.n.push_back(static_cast<int>(g.runs[k].size()));
    means.push_back(group_mean(g, static_cast<int>(k), nm.names));
  }
  if (r.x.size() < 2) throw InputError("effect " + e.name + ": the library holds no finished run of it");
  const int P = r.x.size() >= 3 ? 3 : 2;
  const int G = static_cast<int>(r.x.size()), F = static_cast<int>(nm.names.size());
  Eigen::MatrixXd X(G, P), Y(G, F);
  Eigen::VectorXd w(G);
  for (int k = 0; k < G; ++k) {
    X.row(k) = phi(r.x[k], P).transpose();
    Y.row(k) = means[k].transpose();
    w[k] = r.n[k];
  }
  const Eigen::MatrixXd xtw = X.transpose() * w.asDiagonal();
  r.a_inv = (xtw * X).inverse();
  r.coef = r.a_inv * xtw * Y;
  // Lack of fit: with G settings and P coefficients, sum_k n_k r_kj^2 / S_jj has G - P
  // degrees of freedom under a right model; what exceeds that, per seed weight, is the
  // response's own error (delta^2 / S_jj = (q_j - (G - P)) / sum_k n_k).
  r.discrepancy = Eigen::VectorXd::Zero(F);
  if (G > P) {
    const Eigen::MatrixXd R = Y - X * r.coef;
    for (int j = 0; j < F; ++j) {
      const double sjj = nm.cov(j, j);
      if (!(sjj > 0)) continue;
      double q = 0;
      for (int k = 0; k < G; ++k) q += w[k] * R(k, j) * R(k, j) / sjj;
      r.discrepancy[j] = std::max(0.0, (q - (G - P)) / w.sum()) * sjj;
    }
  }
  // The effect as the file defines it: a strength within its prior. Between the null
  // and the prior's near end the fit would stand for an effect weaker than the file
  // allows, and there a record without an effect finds its noise's best match (two of
  // ten such blind records were given one, both below the prior: docs/diagnosis.md).
  r.x_min = std::min(axis(e, e.lo), axis(e, e.hi));
  r.x_max = std::max(axis(e, e.lo), axis(e, e.hi));
  return r;
}

namespace {

// One measurand over the long runs' piece means: how many have it, their mean and
// their sample variance.
struct Spread {
  int n = 0;
  double mean = 0, var = 0;
};
Spread long_spread(const SlowNoise& slow, const std::string& name) {
  std::vector<double> v;
  for (const auto& r : slow.runs)
    if (auto it = r.find(name); it != r.end()) v.push_back(it->second);
  Spread sp;
  sp.n = static_cast<int>(v.size());
  if (v.empty()) return sp;
  sp.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  // stats::central_moments, not stats::moments: a measurand may be NaN in a piece, and
  // that must reach the caller as NaN rather than as an exception.
  sp.var = v.size() > 1 ? stats::central_moments(v, sp.mean).s2 / static_cast<double>(v.size() - 1) : NAN;
  return sp;
}

}  // namespace

Eigen::VectorXd slow_variance(const SlowNoise& slow, const NoiseModel& nm) {
  const int F = static_cast<int>(nm.names.size());
  Eigen::VectorXd b = Eigen::VectorXd::Constant(F, NAN);
  if (slow.empty()) return b;
  const double n = slow.pieces;
  for (int j = 0; j < F; ++j) {
    const Spread sp = long_spread(slow, nm.names[j]);
    if (sp.n < 3) continue;
    const double s1 = nm.cov(j, j);
    b[j] = std::clamp((sp.var - s1 / n) / (1 - 1 / n), 0.0, s1);
  }
  return b;
}

LabData lab_data(const nlohmann::json& m, const std::string& source, const NoiseModel& nm, double library_window,
                 const SlowNoise* slow) {
  LabData L;
  L.source = source;
  const auto f = feature_map(m);
  std::vector<int> idx;
  for (std::size_t j = 0; j < nm.names.size(); ++j)
    if (f.count(nm.names[j])) {
      L.names.push_back(nm.names[j]);
      idx.push_back(static_cast<int>(j));
    }
  const int F = static_cast<int>(idx.size());
  if (F == 0) throw InputError(source + ": has none of the measurands the library holds");
  L.y.resize(F);
  for (int a = 0; a < F; ++a) L.y[a] = f.at(L.names[a]);
  const double w = window_length(m);
  // A record in pieces: the means over the pieces not in another regime (robust.hpp),
  // whose noise is then that of fewer pieces.
  double kept_share = 1;
  const std::vector<std::map<std::string, double>> per = per_piece(m);
  if (!per.empty() && std::isfinite(library_window) && library_window > 0) {
    const double piece = m["pieces"]["length_s"].get<double>();
    const std::vector<int> kept = regime_pieces(per, nm, std::sqrt(library_window / piece));
    for (int i = 0, k = 0; i < static_cast<int>(per.size()); ++i)
      if (k < static_cast<int>(kept.size()) && kept[k] == i) ++k;
      else L.pieces_left_out.push_back(i);
    if (!L.pieces_left_out.empty())
      for (int a = 0; a < F; ++a) {
        double sum = 0;
        for (int i : kept) sum += per[i].at(L.names[a]);
        L.y[a] = sum / static_cast<double>(kept.size());
      }
    kept_share = static_cast<double>(kept.size()) / static_cast<double>(per.size());
  }
  L.cov = Eigen::MatrixXd::Zero(F, F);
  L.slow = Eigen::VectorXd::Zero(F);
  if (std::isfinite(w) && w > 0 && std::isfinite(library_window)) {
    // A record is one realisation of the process: its scatter is the seeds' scatter,
    // smaller in proportion to a longer window (means of correlated series), the window
    // being the pieces kept.
    const double ratio = library_window / (w * kept_share);
    for (int a = 0; a < F; ++a)
      for (int b = 0; b < F; ++b) L.cov(a, b) = ratio * nm.cov(idx[a], idx[b]);
    L.noise_from = "the library's seed-to-seed covariance, scaled by the window lengths";
    // What a longer record does not average away: (S - b) / m + b = S / m + (1 - 1 / m) b.
    if (slow && !slow->empty() && ratio < 1) {
      const Eigen::VectorXd b = slow_variance(*slow, nm);
      L.slow = Eigen::VectorXd::Zero(F);
      for (int a = 0; a < F; ++a)
        if (std::isfinite(b[idx[a]])) {
          L.slow[a] = b[idx[a]];
          L.cov(a, a) += (1 - ratio) * b[idx[a]];
        }
      L.noise_from += ", plus the slow part measured on " + std::to_string(slow->runs.size()) + " long base runs";
    }
  } else {
    for (int a = 0; a < F; ++a) {
      const std::string& n = L.names[a];
      const auto dot = n.rfind('.');
      const std::string e = n.substr(0, dot), what = n.substr(dot + 1);
      const char* key = what == "mean" ? "mean_ci95" : what == "sd" ? "sd_ci95" : nullptr;
      double sd = nm.sd[idx[a]];
      if (key && m.contains(e) && m[e].contains(key))
        sd = (m[e][key][1].get<double>() - m[e][key][0].get<double>()) / (2 * 1.959964);
      L.cov(a, a) = sd * sd;
    }
    L.noise_from = "its own 95 % intervals (no window: a published table)";
  }
  return L;
}

namespace {

struct Context {
  const LabData& lab;
  const NoiseModel& nm;
  std::vector<int> idx;  // lab measurand -> noise model index
  Eigen::MatrixXd s;     // the noise model on the lab's measurands
  Eigen::VectorXd base;
  double h_base;
};

Eigen::VectorXd restrict(const Eigen::VectorXd& v, const std::vector<int>& idx) {
  Eigen::VectorXd r(static_cast<int>(idx.size()));
  for (std::size_t a = 0; a < idx.size(); ++a) r[a] = v[idx[a]];
  return r;
}

// h is floored at the base model's 1 / base_seeds. An effect's quadratic pools the
// base runs with its own, so near its null h(x) falls below the base's: without the
// floor, log det C credits the effect for being surer, not for explaining the gap,
// and against a long lab record (where the library's noise is the larger part) that
// beat the penalty: a record without an effect was given one at a tenth of its axis.
// `disc`: the responses' lack of fit (on the lab's measurands), added to the noise.
double eval(const Context& c, const Eigen::VectorXd& pred, double h, double* chi2, const Eigen::VectorXd* disc = nullptr) {
  Eigen::MatrixXd cov = c.nm.calibration * (c.lab.cov + std::max(h, c.h_base) * c.s);
  if (disc) cov.diagonal() += *disc;
  return m2ll(c.lab.y - pred, cov, chi2);
}

ModelFit fit_single(const Context& c, const Response& r) {
  ModelFit f;
  f.effects = {r.effect};
  const int n = 241;
  std::vector<double> xs(n), ll(n);
  int best = 0;
  for (int i = 0; i < n; ++i) {
    xs[i] = r.x_min + (r.x_max - r.x_min) * i / (n - 1);
    const Eigen::VectorXd di = restrict(r.d(xs[i]), c.idx);
    ll[i] = eval(c, restrict(r.at(xs[i]), c.idx), r.h(xs[i]), nullptr, &di);
    if (ll[i] < ll[best]) best = i;
  }
  // 95 % profile interval: where -2 log L is within chi2_1(0.95) = 3.84 of its minimum.
  double lo = xs[best], hi = xs[best];
  int ilo = best, ihi = best;
  for (int i = best; i >= 0 && ll[i] <= ll[best] + 3.841; --i) lo = xs[ilo = i];
  for (int i = best; i < n && ll[i] <= ll[best] + 3.841; ++i) hi = xs[ihi = i];
  // A measurand as sure as the gyro's bias check makes the profile narrower than a few
  // grid steps, and the interval would shrink to one grid point beside the truth: look
  // again on a grid 60 times finer around the best, where the interval stays inside it.
  if (ihi - ilo < 6) {
    const int a = std::max(best - 3, 0), b = std::min(best + 3, n - 1), m = 6 * 60 + 1;
    std::vector<double> fx(m), fl(m);
    int fb = 0;
    for (int i = 0; i < m; ++i) {
      fx[i] = xs[a] + (xs[b] - xs[a]) * i / (m - 1);
      const Eigen::VectorXd di = restrict(r.d(fx[i]), c.idx);
      fl[i] = eval(c, restrict(r.at(fx[i]), c.idx), r.h(fx[i]), nullptr, &di);
      if (fl[i] < fl[fb]) fb = i;
    }
    if (fl[fb] <= ll[best]) {
      double flo = fx[fb], fhi = fx[fb];
      int jlo = fb, jhi = fb;
      for (int i = fb; i >= 0 && fl[i] <= fl[fb] + 3.841; --i) flo = fx[jlo = i];
      for (int i = fb; i < m && fl[i] <= fl[fb] + 3.841; ++i) fhi = fx[jhi = i];
      // An end of the fine grid still inside keeps the coarse grid's end there.
      lo = jlo > 0 || a == 0 ? flo : lo;
      hi = jhi < m - 1 || b == n - 1 ? fhi : hi;
      xs.push_back(fx[fb]);
      best = static_cast<int>(xs.size()) - 1;
    }
  }
  f.axis = {xs[best]};
  f.strength = {strength_at(*r.effect, xs[best])};
  f.lo = {strength_at(*r.effect, lo)};
  f.hi = {strength_at(*r.effect, hi)};
  if (f.lo[0] > f.hi[0]) std::swap(f.lo[0], f.hi[0]);
  f.prediction = restrict(r.at(xs[best]), c.idx);
  const Eigen::VectorXd db = restrict(r.d(xs[best]), c.idx);
  f.m2ll = eval(c, f.prediction, r.h(xs[best]), &f.chi2, &db);
  return f;
}

ModelFit fit_pair(const Context& c, const Response& a, const Response& b) {
  ModelFit f;
  f.effects = {a.effect, b.effect};
  const int n = 41;
  const Eigen::VectorXd a0 = restrict(a.at(0), c.idx), b0 = restrict(b.at(0), c.idx);
  double best = INFINITY;
  double bx = 0, by = 0;
  std::vector<std::vector<double>> ll(n, std::vector<double>(n));
  auto x_of = [&](const Response& r, int i) { return r.x_min + (r.x_max - r.x_min) * i / (n - 1); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double xa = x_of(a, i), xb = x_of(b, j);
      // Additive: each effect's change from its own null, on the shared base.
      const Eigen::VectorXd pred = c.base + restrict(a.at(xa), c.idx) - a0 + restrict(b.at(xb), c.idx) - b0;
      const Eigen::VectorXd dij = restrict(a.d(xa) + b.d(xb), c.idx);
      ll[i][j] = eval(c, pred, a.h(xa) + b.h(xb), nullptr, &dij);
      if (ll[i][j] < best) {
        best = ll[i][j];
        bx = xa;
        by = xb;
      }
    }
  double alo = INFINITY, ahi = -INFINITY, blo = INFINITY, bhi = -INFINITY;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (ll[i][j] <= best + 3.841) {
        alo = std::min(alo, x_of(a, i));
        ahi = std::max(ahi, x_of(a, i));
        blo = std::min(blo, x_of(b, j));
        bhi = std::max(bhi, x_of(b, j));
      }
  f.axis = {bx, by};
  f.strength = {strength_at(*a.effect, bx), strength_at(*b.effect, by)};
  f.lo = {strength_at(*a.effect, alo), strength_at(*b.effect, blo)};
  f.hi = {strength_at(*a.effect, ahi), strength_at(*b.effect, bhi)};
  for (int k = 0; k < 2; ++k)
    if (f.lo[k] > f.hi[k]) std::swap(f.lo[k], f.hi[k]);
  f.prediction = c.base + restrict(a.at(bx), c.idx) - a0 + restrict(b.at(by), c.idx) - b0;
  const Eigen::VectorXd dab = restrict(a.d(bx) + b.d(by), c.idx);
  f.m2ll = eval(c, f.prediction, a.h(bx) + b.h(by), &f.chi2, &dab);
  return f;
}

}  // namespace

Diagnosis diagnose(const Groups& g, const EffectsFile& fx, const nlohmann::json& lab_measure, const std::string& source,
                   const DiagnoseOptions& o, const SlowNoise* slow_in) {
  Diagnosis d;
  // The measurands every library run has.
  std::vector<std::string> names;
  for (const auto& [k, v] : g.runs[g.base].front()) {
    bool all = true;
    for (const auto& grp : g.runs)
      for (const auto& r : grp) all = all && r.count(k);
    if (all) names.push_back(k);
  }
  std::vector<std::string> ordered;  // the features' own order, not the map's
  for (const auto& f : features(lab_measure))
    if (std::find(names.begin(), names.end(), f.name) != names.end()) ordered.push_back(f.name);
  d.noise = noise_model(g, ordered);
  d.library_outliers = g.outliers;
  // The long runs' means under the same piece rule as the lab's (robust.hpp).
  const SlowNoise slow_ruled = slow_in ? under_piece_rule(*slow_in, d.noise) : SlowNoise{};
  const SlowNoise* slow = slow_in ? &slow_ruled : nullptr;
  const double lib_window = g.window();
  d.lab = lab_data(lab_measure, source, d.noise, lib_window, slow);
  // The long runs' mean is the reference of a record in pieces: every model's level
  // moves by (long mean - base mean), which is the same as taking it off the lab; its
  // error (the long runs' spread / their count) joins the lab's noise.
  const Eigen::VectorXd base_all = group_mean(g, g.base, d.noise.names);
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(static_cast<int>(d.lab.names.size()));
  const bool in_pieces = lab_measure.contains("pieces") && lab_measure["pieces"].value("count", 0) >= 2;
  if (o.long_reference && slow && !slow->empty() && in_pieces) {
    for (std::size_t a = 0; a < d.lab.names.size(); ++a) {
      const Spread sp = long_spread(*slow, d.lab.names[a]);
      if (sp.n < 3) continue;
      const int j = static_cast<int>(std::find(d.noise.names.begin(), d.noise.names.end(), d.lab.names[a]) - d.noise.names.begin());
      shift[a] = sp.mean - base_all[j];
      d.lab.y[a] -= shift[a];
      d.lab.cov(a, a) += sp.var / sp.n;
    }
    d.lab.noise_from += "; the lab set against the long runs' level (its values here moved by the base runs' mean less the long runs')";
  }
  const LabData& lab = d.lab;
  d.window_ratio = std::isfinite(window_length(lab_measure)) ? lib_window / window_length(lab_measure) : NAN;
  d.names = lab.names;
  Context c{lab, d.noise, {}, {}, {}, 0};
  for (const auto& n : lab.names)
    c.idx.push_back(static_cast<int>(std::find(d.noise.names.begin(), d.noise.names.end(), n) - d.noise.names.begin()));
  const int F = static_cast<int>(c.idx.size());
  c.s.resize(F, F);
  for (int a = 0; a < F; ++a)
    for (int b = 0; b < F; ++b) c.s(a, b) = d.noise.cov(c.idx[a], c.idx[b]);
  const int n_base = static_cast<int>(g.runs[g.base].size());
  c.base = restrict(base_all, c.idx);
  c.h_base = 1.0 / n_base;
  if (slow && !slow->empty()) {
    const Eigen::VectorXd b = slow_variance(*slow, d.noise);
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t j = 0; j < d.noise.names.size(); ++j) {
      const Spread sp = long_spread(*slow, d.noise.names[j]);
      if (sp.n < 3 || !std::isfinite(b[j])) continue;
      const double s1 = d.noise.cov(j, j);
      per[d.noise.names[j]] = {{"slow_fraction", s1 > 0 ? b[j] / s1 : 0.0},
                               {"long_vs_base_z", (sp.mean - base_all[j]) / std::sqrt(sp.var / sp.n + s1 / n_base)}};
    }
    for (int a = 0; a < F; ++a)
      if (per.contains(lab.names[a])) per[lab.names[a]]["shift_to_long_reference"] = shift[a];
    d.slow = {{"long_runs", slow->runs.size()}, {"pieces", slow->pieces}, {"measurands", per},
              {"long_reference", o.long_reference && in_pieces}};
  }

  for (int a = 0; a < F; ++a) {
    Gap x;
    x.name = lab.names[a];
    x.lab = lab.y[a];
    x.model = c.base[a];
    x.gap = x.lab - x.model;
    x.sd = std::sqrt(lab.cov(a, a) + c.s(a, a) * c.h_base);
    x.z = x.gap / x.sd;
    x.p = 2 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::abs(x.z)));
    d.gaps.push_back(x);
  }
  holm(d.gaps, o.alpha);

  const int E = static_cast<int>(fx.effects.size());
  // Per fitted strength, the no-gap test's threshold: the best of E effects must beat
  // the base by chi2_1 at alpha / E (Bonferroni), or the base stands.
  d.penalty = boost::math::quantile(boost::math::complement(boost::math::chi_squared(1), o.alpha / E));
  ModelFit none;
  none.prediction = c.base;
  none.m2ll = eval(c, c.base, c.h_base, &none.chi2);
  std::vector<ModelFit> fits = {none};
  std::vector<Response> resp;
  for (const Effect& e : fx.effects) resp.push_back(response(g, e, d.noise));
  for (const Response& r : resp) {
    fits.push_back(fit_single(c, r));
    const Eigen::VectorXd far = restrict(r.at(1.0) - r.at(0.0), c.idx);
    const Eigen::VectorXd at = fits.back().prediction - restrict(r.at(0.0), c.idx);
    for (int a = 0; a < F; ++a) {
      d.signatures[r.effect->name][lab.names[a]] = far[a] / std::sqrt(c.s(a, a));
      const double gap = d.gaps[a].gap;
      d.explained[r.effect->name][lab.names[a]] = gap != 0 ? at[a] / gap : 0.0;
    }
  }
  for (const Response& r : resp) {
    const Eigen::VectorXd f0 = restrict(r.at(0.0), c.idx);
    auto shift2 = [&](double x) {
      const Eigen::VectorXd dx = restrict(r.at(x), c.idx) - f0;
      Eigen::MatrixXd cov = d.noise.calibration * (lab.cov + std::max(r.h(x), c.h_base) * c.s);
      cov.diagonal() += restrict(r.d(x), c.idx);
      return dx.dot(cov.llt().solve(dx));
    };
    nlohmann::json e = {{"weakest_detectable", nullptr}, {"shift_at_prior_end", std::sqrt(shift2(1.0))}};
    // From the null outwards along the prior: the first strength whose shift beats the penalty.
    const double x_end = std::abs(r.x_max) >= std::abs(r.x_min) ? r.x_max : r.x_min;
    for (int i = 1; i <= 200; ++i) {
      const double x = x_end * i / 200.0;
      if (shift2(x) >= d.penalty) {
        e["weakest_detectable"] = strength_at(*r.effect, x);
        break;
      }
    }
    d.detectability[r.effect->name] = e;
  }
  auto finish = [&](std::vector<ModelFit>& v) {
    for (auto& f : v) {
      const int k = static_cast<int>(f.effects.size());
      f.score = f.m2ll + k * d.penalty;
      // chi2 is already divided by the noise model's calibration (the held-out seeds').
      f.p_residual = chi2_sf(f.chi2, F - k);
    }
    std::sort(v.begin(), v.end(), [](const ModelFit& a, const ModelFit& b) { return a.score < b.score; });
    double z = 0;
    for (auto& f : v) z += (f.weight = std::exp(-(f.score - v.front().score) / 2));
    for (auto& f : v) f.weight /= z;
  };
  finish(fits);
  if (fits.front().p_residual < o.p_unexplained && o.allow_pairs) {
    // No single effect (nor the base) explains the gap: pairs of the best few singles.
    std::vector<const Response*> top;
    for (const auto& f : fits)
      if (f.effects.size() == 1 && static_cast<int>(top.size()) < o.pair_candidates)
        for (const auto& r : resp)
          if (r.effect == f.effects[0]) top.push_back(&r);
    for (std::size_t i = 0; i < top.size(); ++i)
      for (std::size_t j = i + 1; j < top.size(); ++j) fits.push_back(fit_pair(c, *top[i], *top[j]));
    d.pairs_tried = true;
    finish(fits);
  }
  d.ranking = fits;
  const ModelFit& best = d.ranking.front();
  d.best = best.label();
  if (best.p_residual < o.p_unexplained) d.verdict = "none of these";
  else if (best.effects.empty()) d.verdict = "no gap";
  else d.verdict = "effect";
  return d;
}

std::vector<Gap> gaps_against(const LabData& lab, const NoiseModel& nm, const std::vector<nlohmann::json>& runs,
                              double alpha, const Eigen::VectorXd* expected, std::vector<int>* left_out) {
  std::vector<Gap> out;
  if (runs.empty()) return out;
  std::vector<std::map<std::string, double>> f;
  for (const auto& r : runs) f.push_back(feature_map(r));
  // Two confirmation runs have no median to judge by; the fitted model's expectation
  // stands in for it.
  std::vector<int> at;  // lab measurand -> noise model index
  for (const auto& n : lab.names) at.push_back(static_cast<int>(std::find(nm.names.begin(), nm.names.end(), n) - nm.names.begin()));
  std::vector<int> used;
  for (std::size_t i = 0; i < f.size(); ++i) {
    bool in = true;
    for (std::size_t a = 0; expected && a < lab.names.size(); ++a)
      in = in && std::abs(f[i].at(lab.names[a]) - (*expected)[static_cast<int>(a)]) <= kPieceReject * nm.sd[at[a]];
    if (in) used.push_back(static_cast<int>(i));
  }
  if (used.empty())
    for (std::size_t i = 0; i < f.size(); ++i) used.push_back(static_cast<int>(i));
  if (left_out) {
    for (int i = 0, k = 0; i < static_cast<int>(f.size()); ++i) {
      if (k < static_cast<int>(used.size()) && used[k] == i)
        ++k;
      else
        left_out->push_back(i);
    }
  }
  for (std::size_t a = 0; a < lab.names.size(); ++a) {
    const std::string& n = lab.names[a];
    const int j = at[a];
    double m = 0;
    for (int i : used) m += f[i].at(n);
    m /= static_cast<double>(used.size());
    Gap x;
    x.name = n;
    x.lab = lab.y[a];
    x.model = m;
    x.gap = x.lab - m;
    x.sd = std::sqrt(lab.cov(a, a) + nm.cov(j, j) / static_cast<double>(used.size()));
    x.z = x.gap / x.sd;
    x.p = 2 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::abs(x.z)));
    out.push_back(x);
  }
  holm(out, alpha);
  return out;
}

int failing(const std::vector<Gap>& g) {
  int n = 0;
  for (const auto& x : g) n += x.significant;
  return n;
}

nlohmann::json to_json(const Diagnosis& d) {
  nlohmann::json j;
  j["verdict"] = d.verdict;
  j["best"] = d.best;
  j["measurands"] = d.names;
  j["penalty_per_strength"] = d.penalty;
  j["pairs_tried"] = d.pairs_tried;
  j["window_ratio_library_to_lab"] = std::isfinite(d.window_ratio) ? nlohmann::json(d.window_ratio) : nlohmann::json();
  j["slow_noise"] = d.slow;
  j["outliers"] = {{"library_runs_left_out", d.library_outliers.runs},
                   {"library_runs_beyond_the_line_by_measurand", d.library_outliers.by_measurand},
                   {"lab_pieces_left_out", d.lab.pieces_left_out}};
  j["lab_noise_from"] = d.lab.noise_from;
  j["noise"] = {{"dof", d.noise.dof},
                {"shrinkage", d.noise.shrinkage},
                {"calibration", d.noise.calibration},
                {"held_out_runs", d.noise.held_out},
                {"dropped_constant", d.noise.dropped}};
  for (const auto& g : d.gaps)
    j["gaps"].push_back({{"measurand", g.name}, {"lab", g.lab}, {"base", g.model}, {"gap", g.gap}, {"sd", g.sd},
                         {"ci95", {g.gap - 1.959964 * g.sd, g.gap + 1.959964 * g.sd}}, {"z", g.z}, {"p", g.p},
                         {"significant", g.significant}});
  j["failing_base"] = failing(d.gaps);
  for (const auto& f : d.ranking) {
    nlohmann::json e{{"model", f.label()}, {"family", joined_families(f.effects)}, {"score", f.score}, {"m2ll", f.m2ll}, {"chi2", f.chi2},
                     {"p_residual", f.p_residual}, {"weight", f.weight}};
    for (std::size_t k = 0; k < f.effects.size(); ++k) {
      const Effect& x = *f.effects[k];
      // A strength at a prior's end may want the prior widened (the fit stops there).
      const bool edge = std::abs(f.axis[k] - axis(x, x.lo)) < 1e-9 || std::abs(f.axis[k] - axis(x, x.hi)) < 1e-9;
      e["strengths"].push_back({{"effect", x.name},
                                {"value", f.strength[k]},
                                {"ci95", {f.lo[k], f.hi[k]}},
                                {"null", x.null_value},
                                {"prior", {x.lo, x.hi}},
                                {"at_prior_edge", edge},
                                {"unit", x.unit}});
    }
    j["ranking"].push_back(e);
  }
  j["signatures_sd_per_prior_span"] = d.signatures;
  j["gap_fraction_explained"] = d.explained;
  j["detectability"] = d.detectability;
  return j;
}

}  // namespace millsim::diagnose
