#include "geometry/lifter_mill.hpp"

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>

#include "core/error.hpp"

namespace millsim {
namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void reject(const std::string& what) {
  throw InputError("lifter mill: " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0) reject(std::string(name) + " = " + num(v) + " must be a positive number");
}

Vec3 on_circle(double radius, double theta, double z) {
  return {radius * std::cos(theta), radius * std::sin(theta), z};
}

// Extrudes the cross-section polyline path[0] -> path[1] -> ... (all at
// z = 0) to z = length, sharing vertices between consecutive faces. Every
// wall below is traced so the mill interior lies to the RIGHT of the path
// seen from +z; with this triangle order each face's right-hand-rule normal
// is its edge direction turned clockwise, i.e. into the mill. One rule for
// shell and lifters keeps the winding argument in a single place.
void extrude_path(TriangleMesh& m, std::initializer_list<Vec3> path, double length) {
  const Vec3 dz(0, 0, length);
  const int first = static_cast<int>(m.vertices.size());
  for (const Vec3& p : path) {
    m.vertices.push_back(p);
    m.vertices.push_back(p + dz);
  }
  for (int e = 0; e + 1 < static_cast<int>(path.size()); ++e) {
    const int a0 = first + 2 * e, a1 = a0 + 1, b0 = a0 + 2, b1 = a0 + 3;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
  }
}

// Shell vertices are shared between neighbouring facets so the cylinder is
// one closed band (2*segments vertices, not 4*segments).
void add_cylinder(TriangleMesh& m, double radius, double length, int segments) {
  for (int i = 0; i < segments; ++i) {
    const double theta = 2 * kPi * i / segments;
    m.vertices.push_back(on_circle(radius, theta, 0));
    m.vertices.push_back(on_circle(radius, theta, length));
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * j, b1 = 2 * j + 1;
    // Going from angle j back to angle i keeps the axis on the right (see extrude_path).
    m.triangles.push_back({b0, a0, a1});
    m.triangles.push_back({b0, a1, b1});
  }
}

// An end wall is a square plate a little wider than the shell, cut into a grid
// of about 0.1 m cells. Only its part inside the shell can be touched; the grid
// keeps every triangle's bounding box local, where a fan from the centre gives
// slivers whose boxes reach across the wall and reach every body near it.
// At most 256 cells a side (0.1 m cells up to a 12.5 m radius, larger cells beyond):
// a radius in mm (762) would otherwise ask for 2.4e8 cells, and 1e10 overflows the int.
int plate_cells(double radius) {
  const double cells = std::ceil(2.04 * radius / 0.1);
  return cells < 256 ? std::max(2, static_cast<int>(cells)) : 256;
}

// The end wall as CAD tools export it: a fan of slivers from the axis to a rim a
// little outside the shell (the benchmark's user-style mesh: docs/performance.md).
TriangleMesh make_fan_disk(double radius, double z, int segments, bool normal_plus_z) {
  TriangleMesh m;
  m.vertices.push_back({0, 0, z});
  for (int i = 0; i < segments; ++i) {
    const double theta = 2 * kPi * i / segments;
    m.vertices.push_back({1.02 * radius * std::cos(theta), 1.02 * radius * std::sin(theta), z});
  }
  for (int i = 0; i < segments; ++i) {
    const int a = 1 + i, b = 1 + (i + 1) % segments;
    if (normal_plus_z)
      m.triangles.push_back({0, a, b});
    else
      m.triangles.push_back({0, b, a});
  }
  return m;
}

TriangleMesh make_disk(double radius, double z, int segments, bool normal_plus_z, bool fan) {
  if (fan) return make_fan_disk(radius, z, segments, normal_plus_z);
  TriangleMesh m;
  const int n = plate_cells(radius);
  const double half = 1.02 * radius, h = 2 * half / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back({-half + i * h, -half + j * h, z});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if (normal_plus_z) {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({a, d, c});
      } else {
        m.triangles.push_back({a, d, b});
        m.triangles.push_back({a, c, d});
      }
    }
  return m;
}

// Distance from the leading foot, along the leading face, to radius R - h.
// The face direction is d = -cos(a) r - sin(a) theta_hat, so |F + t d|^2 =
// R^2 - 2 R t cos(a) + t^2; the smaller root is where the face first reaches
// the apex radius. Written as q / (R cos a + sqrt(disc)) to avoid cancelling
// at small heights. Negative means the face never gets that deep: at steep
// angles the straight face skims the curved shell (its closest approach to
// the axis is R sin a).
double apex_distance(double R, double h, double angle) {
  const double q = h * (2 * R - h);  // R^2 - (R - h)^2
  const double disc = R * R * std::cos(angle) * std::cos(angle) - q;
  if (disc < 0) return -1;
  return q / (R * std::cos(angle) + std::sqrt(disc));
}

void validate(const LifterMillParams& p) {
  require_positive(p.inner_radius, "inner_radius");
  require_positive(p.length, "length");
  require_positive(p.lifter_height, "lifter_height");
  require_positive(p.lifter_base, "lifter_base");
  if (p.segments < 12) reject("segments = " + std::to_string(p.segments) + " must be at least 12");
  if (p.lifters < 0) reject("lifters = " + std::to_string(p.lifters) + " must not be negative");
  if (!std::isfinite(p.first_lifter_deg)) reject("first_lifter_deg must be a finite number");
  const double R = p.inner_radius, h = p.lifter_height;
  if (h > 0.5 * R)
    reject("lifter_height = " + num(h) + " m is taller than half the inner radius (" + num(0.5 * R) + " m)");
  // Negative angles would undercut the face past the leading foot; 90 is tangent.
  if (!std::isfinite(p.lifter_angle_deg) || p.lifter_angle_deg < 0 || p.lifter_angle_deg >= 90)
    reject("lifter_angle_deg = " + num(p.lifter_angle_deg) + " must be in [0, 90)");
  if (p.lifters == 0) return;
  const double base_angle = p.lifter_base / R;
  if (base_angle * p.lifters > 2 * kPi)
    reject("lifter_base = " + num(p.lifter_base) + " m: " + std::to_string(p.lifters) +
           " lifters do not fit around the shell (circumference " + num(2 * kPi * R) + " m)");
  const double a = p.lifter_angle_deg * kPi / 180;
  const double t = apex_distance(R, h, a);
  if (t < 0)
    reject("lifter_angle_deg = " + num(p.lifter_angle_deg) + ": a straight leading face at this angle never reaches " +
           "radius inner_radius - lifter_height = " + num(R - h) + " m (it gets only " + num(R - R * std::sin(a)) +
           " m below the shell); lower the angle or the height");
  const double apex_behind = std::atan2(t * std::sin(a), R - t * std::cos(a));
  if (apex_behind > base_angle)
    reject("lifter_base = " + num(p.lifter_base) + " m is too short for lifter_angle_deg = " +
           num(p.lifter_angle_deg) + ": the apex lies " + num(apex_behind * R) +
           " m of arc behind the leading foot, beyond the trailing foot");
}

// Cross-section points (z = 0) of one lifter whose leading foot is at theta.
struct LifterSection {
  Vec3 lead_foot, apex, trail_foot;
};

LifterSection lifter_section(const LifterMillParams& p, double theta) {
  const double R = p.inner_radius, a = p.lifter_angle_deg * kPi / 180;
  const Vec3 radial(std::cos(theta), std::sin(theta), 0), tangent(-std::sin(theta), std::cos(theta), 0);
  const Vec3 foot = R * radial;
  // Inward, tilted toward the trailing side (-theta).
  const Vec3 dir = -std::cos(a) * radial - std::sin(a) * tangent;
  const double t = apex_distance(R, p.lifter_height, a);
  return {foot, foot + t * dir, on_circle(R, theta - p.lifter_base / R, 0)};
}

}  // namespace

MillParts make_lifter_mill(const LifterMillParams& p) {
  validate(p);
  MillParts parts;
  add_cylinder(parts.shell, p.inner_radius, p.length, p.segments);
  for (int k = 0; k < p.lifters; ++k) {
    const double theta = (p.first_lifter_deg + k * 360.0 / p.lifters) * kPi / 180;
    const LifterSection s = lifter_section(p, theta);
    // Clockwise walk over the lifter (leading foot -> apex -> trailing foot)
    // keeps the charge on the right, so both faces face it. The shell facets
    // under the lifter stay: they are hidden, and keeping them keeps the
    // cylinder a simple, uniform band.
    extrude_path(parts.shell, {s.lead_foot, s.apex, s.trail_foot}, p.length);
  }
  parts.back = make_disk(p.inner_radius, 0, p.segments, true, p.fan_walls);
  parts.front = make_disk(p.inner_radius, p.length, p.segments, false, p.fan_walls);
  return parts;
}

}  // namespace millsim
