#include "tracker/rim_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace millsim::tracker {
namespace {

double luma(const Image& img, int x, int y) {
  const std::uint8_t* p = img.at(x, y);
  return (p[0] + p[1] + p[2]) / 3.0;
}

struct Circle {
  double u, v, r;
};

// Kasa: minimise sum (u^2 + v^2 + D u + E v + F)^2, linear in D, E, F.
Circle algebraic_fit(const std::vector<std::array<double, 2>>& p) {
  double s[3][4] = {};
  for (const auto& q : p) {
    const double row[3] = {q[0], q[1], 1}, rhs = -(q[0] * q[0] + q[1] * q[1]);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) s[i][j] += row[i] * row[j];
      s[i][3] += row[i] * rhs;
    }
  }
  for (int c = 0; c < 3; ++c) {  // Gauss-Jordan with partial pivoting
    int piv = c;
    for (int r = c + 1; r < 3; ++r)
      if (std::abs(s[r][c]) > std::abs(s[piv][c])) piv = r;
    std::swap(s[c], s[piv]);
    for (int r = 0; r < 3; ++r) {
      if (r == c || s[c][c] == 0) continue;
      const double f = s[r][c] / s[c][c];
      for (int k = c; k < 4; ++k) s[r][k] -= f * s[c][k];
    }
  }
  const double D = s[0][3] / s[0][0], E = s[1][3] / s[1][1], F = s[2][3] / s[2][2];
  return {-D / 2, -E / 2, std::sqrt(std::max(0.0, D * D / 4 + E * E / 4 - F))};
}

// Gauss-Newton on the geometric distances |p - c| - r.
Circle refine(Circle c, const std::vector<std::array<double, 2>>& p) {
  for (int it = 0; it < 10; ++it) {
    double A[3][3] = {}, b[3] = {};
    for (const auto& q : p) {
      const double du = q[0] - c.u, dv = q[1] - c.v, d = std::hypot(du, dv);
      if (d == 0) continue;
      const double J[3] = {-du / d, -dv / d, -1}, res = d - c.r;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) A[i][j] += J[i] * J[j];
        b[i] -= J[i] * res;
      }
    }
    // 3x3 solve by Cramer's rule (well conditioned for a full circle of points).
    auto det3 = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d0 = det3(A);
    if (d0 == 0) break;
    double x[3];
    for (int k = 0; k < 3; ++k) {
      double m[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] = j == k ? b[i] : A[i][j];
      x[k] = det3(m) / d0;
    }
    c.u += x[0], c.v += x[1], c.r += x[2];
    if (std::abs(x[0]) + std::abs(x[1]) + std::abs(x[2]) < 1e-9) break;
  }
  return c;
}

}  // namespace

RimFit fit_rim(const Image& img) {
  const int W = img.width, H = img.height;
  if (W < 16 || H < 16) throw InputError("rim calibration: frame too small");
  // The surround's level from the image border (the median of its pixels).
  std::vector<double> border;
  for (int x = 0; x < W; ++x) border.push_back(luma(img, x, 0)), border.push_back(luma(img, x, H - 1));
  for (int y = 0; y < H; ++y) border.push_back(luma(img, 0, y)), border.push_back(luma(img, W - 1, y));
  std::nth_element(border.begin(), border.begin() + border.size() / 2, border.end());
  const double bg = border[border.size() / 2];
  // The mill's level: the median of the pixels well above the surround.
  std::vector<double> lit;
  double su = 0, sv = 0;
  for (int y = 0; y < H; y += 2)
    for (int x = 0; x < W; x += 2) {
      const double l = luma(img, x, y);
      if (l > bg + 20) lit.push_back(l), su += x, sv += y;
    }
  if (lit.size() < 100) throw InputError("rim calibration: no lit mill against a dark surround in the frame");
  const double cu = su / lit.size(), cv = sv / lit.size();
  std::nth_element(lit.begin(), lit.begin() + lit.size() / 2, lit.end());
  // The edge is found in two steps along each ray from the centroid: the last
  // crossing of a low threshold a quarter of the way up from the surround (a
  // shadowed stretch of shell next to the rim stays above it) locates it; then
  // the crossing of the local midpoint, between the surround and the level
  // 2 px inside, places it. A fixed threshold would put it where the rim is
  // dim further out than where it is bright, and move the centre.
  const double level = bg + 0.25 * (lit[lit.size() / 2] - bg);
  auto sample = [&](double u, double v, double& l) {
    const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
    if (iu < 0 || iv < 0 || iu + 1 >= W || iv + 1 >= H) return false;
    const double fu = u - iu, fv = v - iv;  // bilinear
    l = (1 - fu) * (1 - fv) * luma(img, iu, iv) + fu * (1 - fv) * luma(img, iu + 1, iv) +
        (1 - fu) * fv * luma(img, iu, iv + 1) + fu * fv * luma(img, iu + 1, iv + 1);
    return true;
  };
  std::vector<std::array<double, 2>> pts;
  const int rays = 720;
  const double step = 0.25, rmax = std::hypot(W, H);
  for (int k = 0; k < rays; ++k) {
    const double a = 2 * M_PI * k / rays, du = std::cos(a), dv = std::sin(a);
    double last = -1, prev_l = -1, l = 0;
    bool inside = true;
    for (double r = 0; r < rmax; r += step) {
      if (!sample(cu + r * du, cv + r * dv, l)) {
        inside = false;
        break;
      }
      if (prev_l >= level && l < level) last = r;
      prev_l = l;
    }
    // A ray that reaches the border still lit has no rim (the mill is cut by the image edge).
    if (last <= 0 || (!inside && prev_l >= level)) continue;
    double l_in = 0;
    if (!sample(cu + (last - 2) * du, cv + (last - 2) * dv, l_in)) continue;
    const double mid = 0.5 * (bg + l_in);
    double p_l = -1, edge = -1;
    for (double r = last - 2; r <= last + 2; r += step) {
      if (!sample(cu + r * du, cv + r * dv, l)) break;
      if (p_l >= mid && l < mid) edge = r - step * (mid - l) / (p_l - l);
      p_l = l;
    }
    if (edge > 0) pts.push_back({cu + edge * du, cv + edge * dv});
  }
  if (pts.size() < 90) throw InputError("rim calibration: the rim is found on too few rays (" + std::to_string(pts.size()) + " of 720)");
  Circle c = refine(algebraic_fit(pts), pts);
  // Drop what is not the rim (a lifter tip, a ball on the rim) and fit again.
  std::vector<std::array<double, 2>> kept;
  for (const auto& q : pts)
    if (std::abs(std::hypot(q[0] - c.u, q[1] - c.v) - c.r) < 3) kept.push_back(q);
  if (kept.size() < 90) throw InputError("rim calibration: the edge found is not a circle");
  c = refine(c, kept);
  double ss = 0;
  for (const auto& q : kept) ss += std::pow(std::hypot(q[0] - c.u, q[1] - c.v) - c.r, 2);
  RimFit f;
  f.u0 = c.u, f.v0 = c.v, f.radius_px = c.r;
  f.rms_px = std::sqrt(ss / kept.size());
  f.points = static_cast<int>(kept.size());
  return f;
}

std::array<std::array<double, 3>, 2> rim_calibration(const RimFit& fit, double rim_radius_m) {
  const double s = rim_radius_m / fit.radius_px;
  return {{{s, 0, -s * fit.u0}, {0, -s, s * fit.v0}}};
}

}  // namespace millsim::tracker
