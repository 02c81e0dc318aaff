#include "configs/transition.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace millsim::configs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double quantile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double h = p * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(h);
  return i + 1 < v.size() ? v[i] + (h - i) * (v[i + 1] - v[i]) : v[i];
}

double first_crossing(const std::vector<double>& x, const std::vector<double>& y, double level) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (y[i] >= level) {
      if (i == 0) return x[0];
      return x[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (x[i] - x[i - 1]);
    }
  }
  return kNaN;
}

// The estimate on the seeds' means, then on each bootstrap replicate of the seeds.
Transition bootstrap(const Curve& c, std::uint64_t seed, int replicates,
                     const std::function<double(const std::vector<double>&, const std::vector<double>&)>& f) {
  std::vector<double> x, y;
  for (const CurvePoint& p : c) {
    x.push_back(p.speed);
    y.push_back(p.mean);
  }
  Transition t;
  t.speed = f(x, y);
  t.lo = t.hi = kNaN;
  bool spread = false;
  for (const CurvePoint& p : c) spread |= p.values.size() > 1;
  if (!spread || !std::isfinite(t.speed)) return t;
  std::mt19937_64 rng(seed);
  std::vector<double> est;
  std::vector<double> yb(y.size());
  for (int r = 0; r < replicates; ++r) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto& v = c[i].values;
      std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
      double s = 0;
      for (std::size_t k = 0; k < v.size(); ++k) s += v[pick(rng)];
      yb[i] = s / v.size();
    }
    est.push_back(f(x, yb));
  }
  t.lo = quantile(est, 0.025);
  t.hi = quantile(est, 0.975);
  return t;
}

}  // namespace

double hinge_breakpoint(const std::vector<double>& x, const std::vector<double>& y, double* slope_below,
                        double* slope_above) {
  const std::size_t n = x.size();
  if (n < 4) return kNaN;
  double best = INFINITY, at = kNaN, b1 = kNaN, b2 = kNaN;
  const double lo = x[1], hi = x[n - 2];
  const int steps = std::max(1, static_cast<int>(std::ceil((hi - lo) / 0.25)));
  for (int s = 0; s <= steps; ++s) {
    const double x0 = lo + (hi - lo) * s / steps;
    // Normal equations of the 3-parameter fit: the bootstrap makes millions of these.
    Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Aty = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d a(1, std::min(x[i] - x0, 0.0), std::max(x[i] - x0, 0.0));
      AtA += a * a.transpose();
      Aty += a * y[i];
    }
    const Eigen::Vector3d c = AtA.ldlt().solve(Aty);
    double rss = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = c(0) + c(1) * std::min(x[i] - x0, 0.0) + c(2) * std::max(x[i] - x0, 0.0) - y[i];
      rss += r * r;
    }
    if (rss < best) {
      best = rss;
      at = x0;
      b1 = c(1);
      b2 = c(2);
    }
  }
  if (slope_below) *slope_below = b1;
  if (slope_above) *slope_above = b2;
  return at;
}

Transition transition_of(const Curve& c, std::uint64_t seed, int replicates) {
  Transition t = bootstrap(c, seed, replicates, [](const std::vector<double>& x, const std::vector<double>& y) {
    return hinge_breakpoint(x, y);
  });
  std::vector<double> x, y;
  for (const CurvePoint& p : c) {
    x.push_back(p.speed);
    y.push_back(p.mean);
  }
  (void)hinge_breakpoint(x, y, &t.slope_below, &t.slope_above);
  return t;
}

Transition crossing_of(const Curve& c, double level, std::uint64_t seed, int replicates) {
  return bootstrap(c, seed, replicates, [level](const std::vector<double>& x, const std::vector<double>& y) {
    return first_crossing(x, y, level);
  });
}

}  // namespace millsim::configs
