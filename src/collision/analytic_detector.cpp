// Analytic backend for spheres and cylinders. Body pairs come from a uniform
// cell list (the standard DEM neighbour search, O(N), where Bullet's dynamic tree
// grows faster than N at 20,000 balls: docs/notes/bullet-at-dem-scale.md).
// Body-mesh pairs use Bullet's BVH of each part, queried in the mill frame, then
// a closed-form test against each candidate triangle (cylinder_contact.hpp for
// cylinders). Closed forms give a cylinder's line contact its two ends exactly,
// where GJK's manifolds rock it from end to end (tests/test_cylinder_contact.cpp).
#include <algorithm>
#include <cmath>
#include <map>

#include "collision/bullet_convert.hpp"
#include "collision/closest_point.hpp"
#include "collision/cylinder_contact.hpp"
#include "collision/detector.hpp"
#include "collision/mesh_bvh.hpp"

namespace millsim {
namespace {

// Mill-frame rotation by the mill angle (world = R(theta) mill).
struct Rot {
  double cs = 1, sn = 0;
  Vec3 to_world(const Vec3& u) const { return Vec3(cs * u.x() - sn * u.y(), sn * u.x() + cs * u.y(), u.z()); }
  Vec3 to_mill(const Vec3& u) const { return Vec3(cs * u.x() + sn * u.y(), -sn * u.x() + cs * u.y(), u.z()); }
};


// A ridge of a mesh part seen from the charge (a lifter's apex): where a cylinder's
// side can touch without either face's test seeing it.
struct ConvexEdge {
  Vec3 e0, e1, na, nb;
};

struct Part {
  std::unique_ptr<MeshBvh> bvh;
  double rho_min, z_lo, z_hi;                     // m, nearest approach to the axis; axial extent
  std::vector<std::vector<ConvexEdge>> edges;     // per triangle, each ridge listed once
};

double distance_to_axis(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Eigen::Vector2d p[3] = {{p0.x(), p0.y()}, {p1.x(), p1.y()}, {p2.x(), p2.y()}};
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& w) { return u.x() * w.y() - u.y() * w.x(); };
  const double c0 = cross(p[1] - p[0], -p[0]), c1 = cross(p[2] - p[1], -p[1]), c2 = cross(p[0] - p[2], -p[2]);
  if ((c0 >= 0 && c1 >= 0 && c2 >= 0) || (c0 <= 0 && c1 <= 0 && c2 <= 0)) return 0;
  auto seg = [](const Eigen::Vector2d& a, const Eigen::Vector2d& c) {
    const Eigen::Vector2d ac = c - a;
    const double l2 = ac.squaredNorm();
    const double t = l2 > 0 ? std::clamp(-a.dot(ac) / l2, 0.0, 1.0) : 0.0;
    return (a + t * ac).norm();
  };
  return std::min({seg(p[0], p[1]), seg(p[1], p[2]), seg(p[2], p[0])});
}

Part make_part(const TriangleMesh& mesh) {
  Part part;
  part.bvh = std::make_unique<MeshBvh>(mesh);
  part.rho_min = 1e300;
  part.z_lo = 1e300;
  part.z_hi = -1e300;
  for (const auto& t : mesh.triangles) {
    part.rho_min = std::min(part.rho_min, distance_to_axis(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]));
    for (int k = 0; k < 3; ++k) {
      part.z_lo = std::min(part.z_lo, mesh.vertices[t[k]].z());
      part.z_hi = std::max(part.z_hi, mesh.vertices[t[k]].z());
    }
  }
  // Shared edges whose neighbouring face bends away from the charge.
  part.edges.resize(mesh.triangles.size());
  std::map<std::pair<int, int>, int> first;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v0 = mesh.triangles[t][k], v1 = mesh.triangles[t][(k + 1) % 3];
      const auto key = std::minmax(v0, v1);
      auto it = first.find(key);
      if (it == first.end()) {
        first[key] = t;
        continue;
      }
      const int u = it->second;
      const Vec3 nu = mesh.normal(u), nt = mesh.normal(t);
      int far = 0;
      for (int j = 0; j < 3; ++j)
        if (mesh.triangles[t][j] != v0 && mesh.triangles[t][j] != v1) far = mesh.triangles[t][j];
      const double bend = (mesh.vertices[far] - mesh.vertices[v0]).dot(nu);
      if (bend < -1e-9 * (mesh.vertices[v1] - mesh.vertices[v0]).norm() && nu.dot(nt) < 0.9999)
        part.edges[u].push_back(ConvexEdge{mesh.vertices[v0], mesh.vertices[v1], nu, nt});
    }
  return part;
}

struct SphereQuery final : btTriangleCallback {
  Vec3 c;  // centre, mill frame
  double r = 0;
  int a = 0, b = 0;
  Rot rot;
  const std::vector<Vec3>* normals = nullptr;
  std::vector<RawContact>* out = nullptr;

  void processTriangle(btVector3* t, int, int index) override {
    const Vec3 p = closest_point_on_triangle(c, from_bt(t[0]), from_bt(t[1]), from_bt(t[2]));
    const Vec3 d = c - p;
    const double d2 = d.squaredNorm();
    // One-sided: a triangle only pushes spheres whose centre is on its inner side.
    if (d2 >= r * r || d.dot((*normals)[index]) <= 0) return;
    const double dist = std::sqrt(d2);
    const Vec3 n = dist > 0 ? Vec3(d / dist) : (*normals)[index];
    out->push_back(RawContact{a, b, rot.to_world(p), rot.to_world(n), r - dist});
  }
};

struct CylinderQuery final : btTriangleCallback {
  Vec3 c, axis;  // mill frame
  double h = 0, r = 0;
  int a = 0, b = 0;
  Rot rot;
  const Part* part = nullptr;
  std::vector<RawContact>* out = nullptr;

  void processTriangle(btVector3* t, int, int index) override {
    const Vec3& n = part->bvh->normals()[index];
    cylinder_triangle(c, axis, h, r, from_bt(t[0]), from_bt(t[1]), from_bt(t[2]), n, [&](const Contact2& k) {
      out->push_back(RawContact{a, b, rot.to_world(k.point), rot.to_world(k.normal), k.depth});
    });
    for (const ConvexEdge& e : part->edges[index]) {
      Contact2 k;
      if (cylinder_edge(c, axis, h, r, e.e0, e.e1, e.na, e.nb, k))
        out->push_back(RawContact{a, b, rot.to_world(k.point), rot.to_world(k.normal), k.depth});
    }
  }
};

class AnalyticDetector final : public CollisionDetector {
  // This step's geometry of one body, world frame.
  struct Primitive {
    Vec3 c = Vec3::Zero(), axis = Vec3::UnitZ();
    double r = 0, h = 0, bound = 0;
    bool cylinder = false;
  };
  struct Packed {
    Vec3 x;
    double r;
    int id;
  };

 public:
  explicit AnalyticDetector(const MillModel& m) {
    for (const auto& part : m.parts) parts_.push_back(make_part(part.mesh));
    // Cell size: the largest bounding diameter among bodies no larger than 1.5x the
    // typical one; bigger bodies (an instrumented ball) are tested against all.
    std::vector<double> d;
    for (const auto& b : m.bodies) d.push_back(2 * b.bounding_radius());
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.empty() ? 1.0 : sorted[sorted.size() / 2];
    for (int i = 0; i < m.body_count(); ++i) {
      (d[i] <= 1.5 * median ? small_ : large_).push_back(i);
      if (d[i] <= 1.5 * median) cell_ = std::max(cell_, d[i]);
      has_cylinders_ |= m.bodies[i].shape == Shape::Cylinder;
    }
    if (cell_ <= 0) cell_ = median > 0 ? median : 1.0;
    prim_.resize(m.bodies.size());
    for (int i = 0; i < m.body_count(); ++i) {
      const BodyModel& b = m.bodies[i];
      Primitive& p = prim_[i];
      p.r = b.radius;
      p.bound = b.bounding_radius();
      p.cylinder = b.shape == Shape::Cylinder;
      p.h = 0.5 * b.length;
      axis_p_.push_back(b.R_bp.transpose() * Vec3::UnitY());  // the body-frame y axis, principal frame
    }
  }

  void detect(const MillModel& m, const MillState& s, std::vector<RawContact>& out) override {
    for (int i = 0; i < m.body_count(); ++i) {
      Primitive& p = prim_[i];
      p.c = s.x[i];
      if (p.cylinder) p.axis = s.q[i] * axis_p_[i];
    }
    body_pairs(out);
    large_pairs(out);
    mesh_pairs(s, out);
  }

 private:
  void touch(const Packed& p, const Packed& q, std::vector<RawContact>& out) const {
    const Vec3 d = p.x - q.x;
    const double d2 = d.squaredNorm(), rr = p.r + q.r;
    if (d2 >= rr * rr || d2 == 0) return;
    if (has_cylinders_) return touch_general(p.id, q.id, out);
    const bool p_first = p.id < q.id;
    const Packed& a = p_first ? p : q;
    const Packed& b = p_first ? q : p;
    const double dist = std::sqrt(d2);
    const Vec3 n = (p_first ? d : Vec3(-d)) / dist;
    const double depth = rr - dist;
    // The midpoint of the overlap: each sphere deforms by half.
    out.push_back(RawContact{a.id, b.id, b.x + n * (b.r - 0.5 * depth), n, depth});
  }

  // Any pair of shapes, normal from the higher index to the lower.
  void touch_general(int i, int j, std::vector<RawContact>& out) const {
    const int a = std::min(i, j), b = std::max(i, j);
    const Primitive& A = prim_[a];
    const Primitive& B = prim_[b];
    if ((A.c - B.c).squaredNorm() >= (A.bound + B.bound) * (A.bound + B.bound)) return;
    Contact2 c;
    bool hit;
    if (A.cylinder && B.cylinder) {
      hit = cylinder_cylinder(A.c, A.axis, A.h, A.r, B.c, B.axis, B.h, B.r, c);
    } else if (A.cylinder) {
      hit = cylinder_sphere(A.c, A.axis, A.h, A.r, B.c, B.r, c, false);
    } else if (B.cylinder) {
      hit = cylinder_sphere(B.c, B.axis, B.h, B.r, A.c, A.r, c, true);
    } else {
      const Vec3 d = A.c - B.c;
      const double dist = d.norm();
      hit = dist < A.r + B.r && dist > 0;
      if (hit) {
        const Vec3 n = d / dist;
        const double depth = A.r + B.r - dist;
        c = Contact2{B.c + n * (B.r - 0.5 * depth), n, depth};
      }
    }
    if (hit) out.push_back(RawContact{a, b, c.point, c.normal, c.depth});
  }

  void body_pairs(std::vector<RawContact>& out) {
    if (small_.size() < 2) return;
    Vec3 lo = prim_[small_[0]].c, hi = lo;
    for (int i : small_) {
      lo = lo.cwiseMin(prim_[i].c);
      hi = hi.cwiseMax(prim_[i].c);
    }
    // A state gone non-finite has no pairs to find; the health watch reports it.
    if (!(lo.allFinite() && hi.allFinite())) return;
    double cell = cell_;
    int nx, ny, nz;
    // Bodies far outside the mill must not make the grid huge: coarsen instead, counting
    // cells in doubles (bodies 1e20 m apart, as a gravity of 1e30 makes them, overflow an int).
    for (;;) {
      const Vec3 n = (((hi - lo) / cell).array().floor() + 1.0).matrix();
      if (n.prod() <= 64.0 * small_.size() + 4096) {
        nx = static_cast<int>(n.x());
        ny = static_cast<int>(n.y());
        nz = static_cast<int>(n.z());
        break;
      }
      cell *= 2;
    }
    const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
    start_.assign(ncell + 1, 0);
    cell_of_.resize(small_.size());
    for (std::size_t k = 0; k < small_.size(); ++k) {
      const Vec3 u = (prim_[small_[k]].c - lo) / cell;
      const int ix = std::min(nx - 1, static_cast<int>(u.x()));
      const int iy = std::min(ny - 1, static_cast<int>(u.y()));
      const int iz = std::min(nz - 1, static_cast<int>(u.z()));
      cell_of_[k] = (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
      ++start_[cell_of_[k] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    // Positions and radii copied in cell order: the pair loops then read memory in sequence.
    packed_.resize(small_.size());
    fill_ = start_;
    for (std::size_t k = 0; k < small_.size(); ++k) {
      const int i = small_[k];
      packed_[fill_[cell_of_[k]]++] = Packed{prim_[i].c, prim_[i].bound, i};
    }
    // Half-shell stencil: each neighbouring cell pair is visited once.
    static const int stencil[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1},
                                       {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},
                                       {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
    for (int iz = 0; iz < nz; ++iz)
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          const std::size_t c = (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
          const std::size_t b0 = start_[c], b1 = start_[c + 1];
          if (b0 == b1) continue;
          for (std::size_t p = b0; p < b1; ++p)
            for (std::size_t q = p + 1; q < b1; ++q) touch(packed_[p], packed_[q], out);
          for (const auto& o : stencil) {
            const int jx = ix + o[0], jy = iy + o[1], jz = iz + o[2];
            if (jx < 0 || jy < 0 || jz < 0 || jx >= nx || jy >= ny || jz >= nz) continue;
            const std::size_t cn = (static_cast<std::size_t>(jz) * ny + jy) * nx + jx;
            for (std::size_t p = b0; p < b1; ++p)
              for (std::size_t q = start_[cn]; q < start_[cn + 1]; ++q) touch(packed_[p], packed_[q], out);
          }
        }
  }

  void large_pairs(std::vector<RawContact>& out) const {
    for (std::size_t k = 0; k < large_.size(); ++k) {
      for (int j : small_) touch_general(large_[k], j, out);
      for (std::size_t l = k + 1; l < large_.size(); ++l) touch_general(large_[k], large_[l], out);
    }
  }

  void mesh_pairs(const MillState& s, std::vector<RawContact>& out) {
    if (parts_.empty()) return;
    Rot rot{std::cos(s.mill_angle), std::sin(s.mill_angle)};
    SphereQuery sq;
    CylinderQuery cq;
    sq.rot = cq.rot = rot;
    sq.out = cq.out = &out;
    for (int i = 0; i < static_cast<int>(prim_.size()); ++i) {
      const Primitive& pr = prim_[i];
      const Vec3 c = rot.to_mill(pr.c);
      const double reach = pr.bound;
      const btVector3 lo(c.x() - reach, c.y() - reach, c.z() - reach);
      const btVector3 hi(c.x() + reach, c.y() + reach, c.z() + reach);
      const double rho = std::hypot(c.x(), c.y());
      for (std::size_t p = 0; p < parts_.size(); ++p) {
        const Part& part = parts_[p];
        if (rho + reach <= part.rho_min || c.z() + reach <= part.z_lo || c.z() - reach >= part.z_hi) continue;
        const int b = -1 - static_cast<int>(p);
        if (!pr.cylinder) {
          sq.c = c;
          sq.r = pr.r;
          sq.a = i;
          sq.b = b;
          sq.normals = &part.bvh->normals();
          part.bvh->shape()->processAllTriangles(&sq, lo, hi);
        } else {
          cq.c = c;
          cq.axis = rot.to_mill(pr.axis);
          cq.h = pr.h;
          cq.r = pr.r;
          cq.a = i;
          cq.b = b;
          cq.part = &part;
          part.bvh->shape()->processAllTriangles(&cq, lo, hi);
        }
      }
    }
  }

  std::vector<Part> parts_;
  double cell_ = 0;
  bool has_cylinders_ = false;
  std::vector<int> small_, large_;
  std::vector<Primitive> prim_;
  std::vector<Vec3> axis_p_;
  std::vector<std::size_t> start_, fill_, cell_of_;
  std::vector<Packed> packed_;
};

}  // namespace

std::unique_ptr<CollisionDetector> make_analytic_detector(const MillModel& m) {
  return std::make_unique<AnalyticDetector>(m);
}

std::unique_ptr<CollisionDetector> make_detector(const MillModel& m) {
  return m.backend == CollisionBackend::Analytic ? make_analytic_detector(m) : make_bullet_detector(m);
}

}  // namespace millsim
