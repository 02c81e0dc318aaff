#pragma once
// Closed-form contacts of cylinders (centre c, unit axis a, half length h,
// radius r) with triangles, spheres and other cylinders. Normals point towards
// the first shape named in each function.
#include <algorithm>
#include <cmath>

#include "collision/segment_distance.hpp"

namespace millsim {

struct Contact2 {
  Vec3 point, normal;
  double depth;
};

// The cylinder's deepest point towards -n on the rim of the end circle at e.
// Where the end face is nearly parallel to the plane (|n_perp| small) the point
// moves smoothly to the face centre, so a cap resting flat acts at its middle.
inline Vec3 rim_support(const Vec3& e, const Vec3& a, double r, const Vec3& n) {
  const Vec3 s = -(n - n.dot(a) * a);
  return e + r * s / std::max(s.norm(), 0.05);
}

// Up to two points (one per end circle) of a cylinder under the plane of
// triangle (p0, p1, p2) with unit normal n, kept when their foot lies inside
// the triangle. A cylinder lying on a face so reports both ends of its line.
template <class Emit>
void cylinder_triangle(const Vec3& c, const Vec3& a, double h, double r, const Vec3& p0, const Vec3& p1,
                       const Vec3& p2, const Vec3& n, Emit&& emit) {
  if ((c - p0).dot(n) <= 0) return;  // one-sided: centre behind the face
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const double d00 = e1.dot(e1), d01 = e1.dot(e2), d11 = e2.dot(e2), det = d00 * d11 - d01 * d01;
  for (double sgn : {1.0, -1.0}) {
    const Vec3 p = rim_support(c + sgn * h * a, a, r, n);
    const double depth = -(p - p0).dot(n);
    if (depth <= 0) continue;
    const Vec3 q = p + depth * n;  // foot on the face
    const Vec3 w = q - p0;
    const double d20 = w.dot(e1), d21 = w.dot(e2);
    const double v = (d11 * d20 - d01 * d21) / det, u = (d00 * d21 - d01 * d20) / det;
    const double tol = 1e-9;
    if (v >= -tol && u >= -tol && u + v <= 1 + tol) emit(Contact2{q, n, depth});
  }
}

// The cylinder's side against a convex mesh edge (a lifter's apex), where no
// face test sees it. The normal must lie between the edge's two face normals.
inline bool cylinder_edge(const Vec3& c, const Vec3& a, double h, double r, const Vec3& e0, const Vec3& e1,
                          const Vec3& na, const Vec3& nb, Contact2& out) {
  const SegmentPair sp = closest_segments(c - h * a, 2 * h * a, e0, e1 - e0);
  if (sp.t <= 1e-9 || sp.t >= 1 - 1e-9 || sp.s <= 1e-9 || sp.s >= 1 - 1e-9) return false;
  const Vec3 d = sp.c1 - sp.c2;
  const double dist = d.norm();
  if (dist >= r || dist == 0) return false;
  const Vec3 n = d / dist;
  // Inside the cone of outward normals of the ridge: not past either face's plane.
  const Vec3 mid = (na + nb).normalized();
  if (n.dot(mid) < std::min(na.dot(mid), nb.dot(mid)) - 1e-9) return false;
  out = Contact2{sp.c2, n, r - dist};
  return true;
}

// Sphere (centre x, radius rs) against the cylinder; normal from the cylinder
// to the sphere, or the reverse when sphere_first is false.
inline bool cylinder_sphere(const Vec3& c, const Vec3& a, double h, double r, const Vec3& x, double rs, Contact2& out,
                            bool sphere_first) {
  const Vec3 d = x - c;
  const double t = d.dot(a);
  const Vec3 radial = d - t * a;
  const double rho = radial.norm();
  const double tc = std::clamp(t, -h, h);
  Vec3 q = c + tc * a + (rho > r ? Vec3(radial * (r / rho)) : radial);
  Vec3 n = x - q;
  double dist = n.norm();
  if (dist >= rs) return false;
  if (dist == 0) {  // centre inside the cylinder: push out through the side
    n = rho > 0 ? Vec3(radial / rho) : Vec3(a.unitOrthogonal());
    dist = 0;
    q = c + tc * a + r * n;
  } else {
    n /= dist;
  }
  const double depth = rs - dist;
  out = Contact2{q, sphere_first ? n : Vec3(-n), depth};
  return true;
}

// Two cylinders. Nearly parallel axes (the 2D charge) touch along a line: the
// contact sits at the middle of the axial overlap. Otherwise the sides meet
// where the axes pass closest, as for capsules (end caps are not modelled in
// that case: docs/contact.md). Normal from the second to the first.
inline bool cylinder_cylinder(const Vec3& c1, const Vec3& a1, double h1, double r1, const Vec3& c2, const Vec3& a2,
                              double h2, double r2, Contact2& out) {
  if (std::abs(a1.dot(a2)) > std::cos(5.0 * M_PI / 180)) {
    const Vec3 u = a1;
    const Vec3 d = c1 - c2;
    const Vec3 perp = d - d.dot(u) * u;
    const double dist = perp.norm();
    if (dist >= r1 + r2 || dist == 0) return false;
    const double t2 = -d.dot(u);  // centre 2 along u, from centre 1
    const double lo = std::max(-h1, t2 - h2), hi = std::min(h1, t2 + h2);
    if (hi <= lo) return false;
    const Vec3 n = perp / dist;
    const double depth = r1 + r2 - dist;
    const Vec3 on_axis1 = c1 + 0.5 * (lo + hi) * u;
    out = Contact2{on_axis1 - n * (r1 - 0.5 * depth), n, depth};
    return true;
  }
  const SegmentPair sp = closest_segments(c1 - h1 * a1, 2 * h1 * a1, c2 - h2 * a2, 2 * h2 * a2);
  const Vec3 d = sp.c1 - sp.c2;
  const double dist = d.norm();
  if (dist >= r1 + r2 || dist == 0) return false;
  const Vec3 n = d / dist;
  const double depth = r1 + r2 - dist;
  out = Contact2{sp.c2 + n * (r2 - 0.5 * depth), n, depth};
  return true;
}

}  // namespace millsim
