#include "measure/charge_motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace millsim::measure {

ChargeMotion charge_motion(const std::string& run, double from, int bins, double to) {
  return charge_motion(read_charge_series(run), from, bins, to);
}

ChargeMotion charge_motion(const ChargeSeries& cs, double from, int bins, double to) {
  const std::vector<double>& t = cs.t;
  const std::vector<double>&x = cs.x, &v = cs.v;
  const std::vector<double>&radius = cs.radius, &instrumented = cs.instrumented;
  const double R = cs.mill_radius;
  const std::size_t n = radius.size();
  ChargeMotion c;
  plots::Grid g;
  g.nx = g.ny = bins;
  g.x0 = g.y0 = -R;
  g.x1 = g.y1 = R;
  g.v.assign(static_cast<std::size_t>(bins) * bins, 0.0);
  std::vector<double> count(g.v.size(), 0.0);
  std::vector<double> vx(g.v.size(), 0.0), vy(g.v.size(), 0.0);
  const int nang = 180;  // 2-degree bins around the shell
  std::vector<double> band(nang, 0.0);
  double d_body = 0;
  int charge = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (instrumented[i] == 0) {
      d_body += 2 * radius[i];
      ++charge;
    }
  if (charge == 0) throw InputError(cs.source + ": no charge bodies");
  d_body /= charge;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from || t[k] > to) continue;
    ++c.samples;
    for (std::size_t i = 0; i < n; ++i) {
      if (instrumented[i] != 0) continue;
      const double px = x[3 * (k * n + i)], py = x[3 * (k * n + i) + 1];
      const int bx = static_cast<int>((px + R) / (2 * R) * bins), by = static_cast<int>((py + R) / (2 * R) * bins);
      if (bx >= 0 && by >= 0 && bx < bins && by < bins) {
        const std::size_t cell = static_cast<std::size_t>(by) * bins + bx;
        count[cell] += 1;
        vx[cell] += v[3 * (k * n + i)];
        vy[cell] += v[3 * (k * n + i) + 1];
      }
      if (std::hypot(px, py) > R - 1.5 * d_body) {
        // Angle from the bottom, positive towards +x (the lifted side).
        const double a = std::atan2(px, -py) * 180 / M_PI;
        band[std::clamp(static_cast<int>((a + 180) / 2), 0, nang - 1)] += 1;
      }
    }
  }
  if (c.samples == 0) throw InputError(cs.source + ": no samples after t = " + std::to_string(from) + " s");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.mean_speed = c.occupancy = g;
  std::vector<double> occupied;
  for (std::size_t cell = 0; cell < count.size(); ++cell) {
    c.occupancy.v[cell] = count[cell] > 0 ? count[cell] / c.samples : nan;
    c.mean_speed.v[cell] = count[cell] > 0 ? std::hypot(vx[cell], vy[cell]) / count[cell] : nan;
    if (count[cell] > 0) occupied.push_back(count[cell]);
  }
  std::sort(occupied.begin(), occupied.end());
  const double half_median = 0.5 * occupied[occupied.size() / 2];
  double best = 1e300;
  for (std::size_t cell = 0; cell < count.size(); ++cell) {
    if (count[cell] < half_median) continue;
    const double s = c.mean_speed.v[cell];
    if (s < best) {
      best = s;
      c.coc_x = g.x0 + (cell % bins + 0.5) * (g.x1 - g.x0) / bins;
      c.coc_y = g.y0 + (cell / bins + 0.5) * (g.y1 - g.y0) / bins;
    }
  }
  // The contiguous arc around the bottom where the shell band is occupied.
  std::vector<double> sorted_band = band;
  std::sort(sorted_band.begin(), sorted_band.end());
  double peak = 0;
  int at = nang / 2;
  for (int a = 0; a < nang; ++a)
    if (band[a] > peak) {
      peak = band[a];
      at = a;
    }
  const double level = 0.5 * peak;
  int lo = at, hi = at;
  while (lo > 0 && band[lo - 1] >= level) --lo;
  while (hi < nang - 1 && band[hi + 1] >= level) ++hi;
  c.toe_deg = lo * 2.0 - 180;
  c.shoulder_deg = (hi + 1) * 2.0 - 180;
  return c;
}

namespace {

nlohmann::json grid_values(const plots::Grid& g) {
  nlohmann::json a = nlohmann::json::array();
  for (double v : g.v) a.push_back(std::isfinite(v) ? nlohmann::json(std::round(v * 1e4) / 1e4) : nlohmann::json());
  return a;
}

}  // namespace

nlohmann::json to_json(const ChargeMotion& c) {
  return {{"angles", "degrees from the lowest point of the shell, positive on the lifted (+x) side"},
          {"toe_deg", c.toe_deg},
          {"shoulder_deg", c.shoulder_deg},
          {"centre_of_circulation_m", {c.coc_x, c.coc_y}},
          {"samples", c.samples},
          // The time-averaged profile (thesis Figs. 4-7 to 4-9 for the whole charge), for figures
          // across runs: mean charge bodies per bin, rows from y = -R up, null where never visited.
          {"occupancy", {{"bins", c.occupancy.nx}, {"extent_m", {c.occupancy.x0, c.occupancy.x1}}, {"mean_bodies", grid_values(c.occupancy)}}}};
}

}  // namespace millsim::measure
