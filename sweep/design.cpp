// The designs of docs/sweep-format.md: full grid, Sobol, Latin hypercube, a table.
#include <boost/random/sobol.hpp>

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "lab/csv_table.hpp"
#include "sweep/plan.hpp"

namespace millsim::sweep {
namespace {

double unit_of(const Factor& f, const nlohmann::json& v, std::size_t list_index) {
  if (!f.is_range()) return (list_index + 0.5) / f.values.size();
  if (!std::isfinite(f.lo) || !v.is_number()) return NAN;
  return f.unit(v.get<double>());
}

std::vector<Point> grid(const SweepPlan& plan) {
  std::vector<std::vector<nlohmann::json>> axes;
  std::vector<std::vector<double>> units;
  for (const Factor& f : plan.factors) {
    std::vector<nlohmann::json> a;
    std::vector<double> u;
    if (!f.is_range()) {
      a = f.values;
      for (std::size_t i = 0; i < a.size(); ++i) u.push_back((i + 0.5) / a.size());
    } else {
      for (int i = 0; i < f.levels; ++i) {
        const double t = f.levels == 1 ? 0.5 : static_cast<double>(i) / (f.levels - 1);
        a.push_back(f.at(t));
        u.push_back(t);
      }
    }
    axes.push_back(a);
    units.push_back(u);
  }
  std::vector<Point> out;
  std::vector<std::size_t> idx(axes.size(), 0);
  while (true) {
    Point p;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      p.values.push_back(axes[k][idx[k]]);
      p.unit.push_back(units[k][idx[k]]);
    }
    out.push_back(std::move(p));
    // The last factor varies fastest, as a nested loop written in factor order would.
    std::size_t k = axes.size();
    while (k > 0) {
      if (++idx[k - 1] < axes[k - 1].size()) break;
      idx[k - 1] = 0;
      --k;
    }
    if (k == 0) break;
  }
  return out;
}

std::vector<Point> sobol(const SweepPlan& plan) {
  const std::size_t d = plan.factors.size();
  boost::random::sobol gen(d);
  std::vector<Point> out;
  for (int i = 0; i < plan.design.points; ++i) {
    std::vector<double> u(d);
    // Exactly k / 2^64, so a longer design repeats a shorter one's points bit for bit.
    for (auto& x : u) x = std::ldexp(static_cast<double>(gen()), -64);
    out.push_back(point_at(plan, u));
  }
  return out;
}

std::vector<Point> lhs(const SweepPlan& plan) {
  const std::size_t d = plan.factors.size(), n = plan.design.points;
  std::mt19937_64 rng(plan.design.seed);
  // Our own draws and shuffle: std's distributions may differ between library versions.
  auto u01 = [&] { return std::ldexp(static_cast<double>(rng() >> 11), -53); };
  std::vector<std::vector<double>> cols(d, std::vector<double>(n));
  for (auto& c : cols) {
    std::vector<std::size_t> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[i] = i;
    for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng() % i]);
    for (std::size_t i = 0; i < n; ++i) c[i] = (perm[i] + u01()) / n;
  }
  std::vector<Point> out;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> u(d);
    for (std::size_t k = 0; k < d; ++k) u[k] = cols[k][i];
    out.push_back(point_at(plan, u));
  }
  return out;
}

std::vector<Point> table(const SweepPlan& plan) {
  std::vector<std::string> keys;
  for (const Factor& f : plan.factors) keys.push_back(f.key);
  const lab::CsvTable t = lab::read_csv(plan.design.table, keys);
  if (t.rows.empty()) lab::fail_at(plan.design.table, 0, "no rows: an empty design runs nothing");
  std::vector<Point> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Point p;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const double v = t.rows[r][k];
      const Factor& f = plan.factors[k];
      nlohmann::json j = v;
      if (f.integer) j = static_cast<std::int64_t>(std::llround(v));
      if (f.is_range() && std::isfinite(f.lo) && (v < f.lo || v > f.hi))
        lab::fail_at(plan.design.table, t.line[r], f.key + " = " + std::to_string(v) + " is outside its range");
      p.values.push_back(j);
      p.unit.push_back(unit_of(f, j, 0));
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

Point point_at(const SweepPlan& plan, const std::vector<double>& unit) {
  Point p;
  for (std::size_t k = 0; k < plan.factors.size(); ++k) {
    const Factor& f = plan.factors[k];
    p.values.push_back(f.at(unit[k]));
    if (f.is_range()) {
      p.unit.push_back(unit[k]);
    } else {
      const std::size_t i = std::min(f.values.size() - 1, static_cast<std::size_t>(std::clamp(unit[k], 0.0, 1.0) * f.values.size()));
      p.unit.push_back(unit_of(f, p.values.back(), i));
    }
  }
  return p;
}

std::vector<Point> design_points(const SweepPlan& plan) {
  switch (plan.design.kind) {
    case DesignKind::Grid: return grid(plan);
    case DesignKind::Sobol: return sobol(plan);
    case DesignKind::Lhs: return lhs(plan);
    case DesignKind::Table: return table(plan);
  }
  return {};
}

}  // namespace millsim::sweep
