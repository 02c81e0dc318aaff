#include "sweep/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "sweep/surrogate.hpp"

namespace millsim::sweep {
namespace {

constexpr double kZ95 = 1.959963984540054;

double half_sd(const Moment& m) { return (m.hi - m.lo) / (2 * kZ95); }

}  // namespace

std::vector<std::int64_t> replicate_seeds(const SweepPlan& plan, int replicates) {
  std::vector<std::int64_t> seeds = plan.seeds;
  for (std::int64_t k = 1; static_cast<int>(seeds.size()) < replicates; ++k)
    if (std::find(seeds.begin(), seeds.end(), k) == seeds.end()) seeds.push_back(k);
  return seeds;
}

namespace {

std::map<std::int64_t, std::vector<RunRow>> done_by_point(Session& s) {
  std::map<std::int64_t, std::vector<RunRow>> by_point;
  for (RunRow& r : s.catalogue().runs()) {
    auto& v = by_point[r.point];
    if (r.status == "done") v.push_back(std::move(r));
  }
  return by_point;
}

}  // namespace

SeedNoise seed_noise(Session& s) {
  SeedNoise n;
  std::map<std::string, double> ss;
  for (const auto& [id, done] : done_by_point(s)) {
    if (done.size() < 2) continue;
    n.dof += static_cast<int>(done.size()) - 1;
    for (const std::string& m : s.target()->measurands) {
      double mean = 0;
      for (const RunRow& r : done) mean += moment(r.measure, m).value / done.size();
      for (const RunRow& r : done) ss[m] += std::pow(moment(r.measure, m).value - mean, 2);
    }
  }
  if (n.dof > 0)
    for (const auto& [m, v] : ss) n.sd[m] = std::sqrt(v / n.dof);
  return n;
}

std::vector<PointScore> score_points(Session& s) {
  const Target& t = *s.target();
  const SeedNoise noise = seed_noise(s);
  const auto by_point_rows = done_by_point(s);
  std::map<std::int64_t, std::vector<const RunRow*>> by_point;
  for (const auto& [id, rows] : by_point_rows) {
    auto& v = by_point[id];
    for (const RunRow& r : rows) v.push_back(&r);
  }
  std::vector<PointScore> out;
  for (const auto& [id, done] : by_point) {
    PointScore p;
    p.point = id;
    p.runs_done = static_cast<int>(done.size());
    if (done.empty()) {
      out.push_back(p);
      continue;
    }
    double J = 0;
    p.model_order_min = 8;
    p.overlaps_min = 8;
    for (const RunRow* r : done) {
      p.model_order_min = std::min(p.model_order_min, r->verdict.value("model_order", 0));
      p.overlaps_min = std::min(p.overlaps_min, r->verdict.value("overlaps", 0));
    }
    for (const std::string& m : t.measurands) {
      const Moment tm = moment(t.set.summary, m);
      double mean = 0, lo = 1e300, hi = -1e300;
      std::vector<double> v;
      for (const RunRow* r : done) {
        const Moment rm = moment(r->measure, m);
        v.push_back(rm.value);
        mean += rm.value / done.size();
        lo = std::min(lo, rm.lo);
        hi = std::max(hi, rm.hi);
      }
      double var_mean;
      double seed_sd = NAN;
      if (noise.dof > 0) {
        seed_sd = noise.sd.at(m);
        var_mean = seed_sd * seed_sd / v.size();
      } else {
        // No replicates: the run's own interval stands for the seed-to-seed spread. It is
        // narrower than that spread on short runs (docs/calibration.md), so this overfits.
        var_mean = std::pow(half_sd(moment(done.front()->measure, m)), 2) / v.size();
      }
      const double ts = half_sd(tm);
      const double d = mean - tm.value;
      J += d * d / (ts * ts + var_mean);
      p.moments[m] = {{"mean", mean},      {"lo", lo},         {"hi", hi},           {"seed_sd", seed_sd},
                      {"target", tm.value}, {"target_lo", tm.lo}, {"target_hi", tm.hi},
                      {"overlap", lo <= tm.hi && tm.lo <= hi}};
    }
    p.objective = J;
    out.push_back(p);
  }
  return out;
}

namespace {

struct Observations {
  Eigen::MatrixXd X;  // unit-box coordinates of the scored points
  Eigen::VectorXd Y;  // log(1 + J)
  Eigen::VectorXd noise;  // the variance of each Y that J's own sampling implies
  std::size_t points = 0;  // every catalogued point, scored or not
};

Observations observations(Session& s, std::size_t d) {
  std::map<std::int64_t, PointRow> pts;
  for (auto& p : s.catalogue().points()) pts[p.point] = p;
  const std::vector<PointScore> scores = score_points(s);
  double worst = 0;
  for (const auto& sc : scores)
    if (std::isfinite(sc.objective)) worst = std::max(worst, sc.objective);
  const double k = static_cast<double>(s.target()->measurands.size());
  std::vector<Eigen::VectorXd> xs;
  std::vector<double> ys, vs;
  for (const auto& sc : scores) {
    const PointRow& p = pts.at(sc.point);
    Eigen::VectorXd x(d);
    for (std::size_t k = 0; k < d; ++k) x[k] = p.unit[k];
    // A point whose every run failed is as bad as the worst seen, so the search leaves it.
    const double J = sc.runs_done > 0 ? sc.objective : worst;
    if (!std::isfinite(J)) continue;
    xs.push_back(x);
    ys.push_back(std::log1p(J));  // chi-square-like objectives span decades; the log keeps the GP stationary
    // J is a sum of k squared standardized differences: noncentral chi-square with
    // variance 2(k + 2 lambda), lambda ~ J - k. Told this, the GP stops reading seed
    // noise as structure (it did: length scales at their 0.01 floor).
    // The log's slope is taken where J is expected (at least k), so a lucky low J is
    // not given a huge variance.
    const double var_J = 2 * (k + 2 * std::max(J - k, 0.0)), at = 1 + std::max(J, k);
    vs.push_back(var_J / (at * at));
  }
  Observations o;
  o.points = pts.size();
  o.X.resize(xs.size(), d);
  o.Y.resize(xs.size());
  o.noise.resize(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    o.X.row(i) = xs[i].transpose();
    o.Y[i] = ys[i];
    o.noise[i] = vs[i];
  }
  return o;
}

// Per factor: the surrogate's length scale and how far its mean log(1 + J) moves along
// that factor alone, the others held at the best point (a one-at-a-time main effect).
nlohmann::json sensitivity(Session& s, const std::vector<double>& best_unit, std::uint64_t seed) {
  const std::size_t d = best_unit.size();
  const Observations obs = observations(s, d);
  nlohmann::json out = nlohmann::json::array();
  if (obs.X.rows() < 2) return out;
  const GpFit fit = fit_gp(obs.X, obs.Y, obs.noise, seed);
  for (std::size_t k = 0; k < d; ++k) {
    Eigen::VectorXd x(d);
    for (std::size_t j = 0; j < d; ++j) x[j] = best_unit[j];
    double lo = INFINITY, hi = -INFINITY, at_lo = 0, at_hi = 0;
    for (int i = 0; i <= 40; ++i) {
      x[k] = i / 40.0;
      const double m = predict(fit, x).mean;
      if (m < lo) lo = m, at_lo = x[k];
      if (m > hi) hi = m, at_hi = x[k];
    }
    out.push_back({{"factor", s.plan().factors[k].key},
                   {"length_scale_unit_box", fit.length_scales[k]},
                   {"main_effect_log1p_J", hi - lo},
                   {"lowest_at", s.plan().factors[k].at(at_lo)},
                   {"highest_at", s.plan().factors[k].at(at_hi)}});
  }
  return out;
}

}  // namespace

nlohmann::json calibrate(Session& s, const CalibrateOptions& o) {
  const SweepPlan& plan = s.plan();
  const std::size_t d = plan.factors.size();
  const int seeds = static_cast<int>(plan.seeds.size());
  const std::vector<Point> start = design_points(plan);
  nlohmann::json trace = nlohmann::json::array();
  s.run_points(start, "design");
  // More seeds at the first point: the seed-to-seed spread the objective's variance needs.
  if (o.replicates > seeds) s.run_points({start.front()}, "replicate", replicate_seeds(plan, o.replicates));
  while (!s.stopped()) {
    const int total = static_cast<int>(s.catalogue().runs().size());
    const int room = (o.budget - total) / seeds;
    if (room <= 0) break;
    const Observations obs = observations(s, d);
    if (obs.X.rows() < 2) break;
    // Seeded by how far the search is, not by this process's loop count, so a resumed
    // calibration proposes what an uninterrupted one would have.
    const std::uint64_t stage = obs.points;
    const GpFit fit = fit_gp(obs.X, obs.Y, obs.noise, o.seed + 7919 * stage);
    const int q = std::max(1, std::min(room, s.scheduler().slots()));
    const std::vector<Eigen::VectorXd> next = propose_batch(fit, q, o.seed + 104729 * stage);
    if (next.empty()) break;
    std::vector<Point> add;
    for (const auto& u : next) add.push_back(point_at(plan, std::vector<double>(u.data(), u.data() + d)));
    s.run_points(add, "proposed");
  }

  // The summary: every point scored, the best first.
  std::vector<PointScore> scores = score_points(s);
  std::map<std::int64_t, PointRow> pts;
  for (auto& p : s.catalogue().points()) pts[p.point] = p;
  std::vector<PointScore> ranked;
  for (const auto& sc : scores)
    if (std::isfinite(sc.objective)) ranked.push_back(sc);
  std::stable_sort(ranked.begin(), ranked.end(), [](const PointScore& a, const PointScore& b) { return a.objective < b.objective; });
  nlohmann::json best = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(5, ranked.size()); ++i) {
    const PointScore& sc = ranked[i];
    nlohmann::json f = nlohmann::json::object();
    for (std::size_t k = 0; k < d; ++k) f[plan.factors[k].key] = pts.at(sc.point).values[k];
    best.push_back({{"point", sc.point}, {"origin", pts.at(sc.point).origin}, {"factors", f}, {"objective", sc.objective},
                    {"runs", sc.runs_done}, {"model_order", sc.model_order_min}, {"overlaps", sc.overlaps_min},
                    {"measurands", sc.moments}});
  }
  // The thesis's Fig. 5-1 over runs: valid for the first k measurands, and for any k.
  std::vector<int> leading(8, 0), any(8, 0);
  int used = 0;
  for (const RunRow& r : s.catalogue().runs()) {
    ++used;
    if (r.verdict.is_null()) continue;
    for (int k = 1; k <= 8; ++k) {
      leading[k - 1] += r.verdict["model_order"].get<int>() >= k;
      any[k - 1] += r.verdict["overlaps"].get<int>() >= k;
    }
  }
  // Best objective against runs spent, in the order the runs were catalogued.
  double running_best = INFINITY;
  std::map<std::int64_t, double> J;
  for (const auto& sc : scores) J[sc.point] = sc.objective;
  std::map<std::int64_t, int> last_run;
  int n = 0;
  for (const RunRow& r : s.catalogue().runs()) last_run[r.point] = ++n;
  std::vector<std::pair<int, double>> at;
  for (const auto& [p, k] : last_run) at.push_back({k, J[p]});
  std::sort(at.begin(), at.end());
  for (const auto& [k, j] : at) {
    if (std::isfinite(j)) running_best = std::min(running_best, j);
    trace.push_back({k, std::isfinite(running_best) ? nlohmann::json(running_best) : nlohmann::json()});
  }
  const SeedNoise noise = seed_noise(s);
  nlohmann::json noise_j = {{"dof", noise.dof}, {"sd", noise.sd}};
  nlohmann::json sens = nlohmann::json::array();
  if (!ranked.empty()) sens = sensitivity(s, pts.at(ranked.front().point).unit, o.seed);
  return {{"target", s.target()->spec},  {"seed_to_seed", noise_j},  {"measurands", s.target()->measurands}, {"budget", o.budget},
          {"runs", used},                 {"points", scores.size()},               {"best", best},
          {"sensitivity", sens}, {"valid_runs_leading", leading}, {"valid_runs_any", any},                {"best_objective_by_runs", trace}};
}

}  // namespace millsim::sweep
