// Sphere-only backend. Sphere pairs come from a uniform cell list (the standard
// DEM neighbour search, O(N), where Bullet's dynamic tree grows faster than N at
// 20,000 balls: shared/notes/bullet-at-dem-scale.md). Sphere-mesh pairs use
// Bullet's BVH of each part, queried in the mill frame, then an exact
// closest-point test against each candidate triangle.
#include <algorithm>
#include <cmath>

#include "collision/closest_point.hpp"
#include "collision/detector.hpp"
#include "collision/mesh_bvh.hpp"

namespace millsim {
namespace {

struct TriangleQuery final : btTriangleCallback {
  Vec3 c;        // sphere centre, mill frame
  double r = 0;
  int a = 0, b = 0;
  double cs = 1, sn = 0;  // mill rotation, to bring results back to the world
  const std::vector<Vec3>* normals = nullptr;
  std::vector<RawContact>* out = nullptr;

  void processTriangle(btVector3* t, int, int index) override {
    const Vec3 p = closest_point_on_triangle(c, Vec3(t[0].x(), t[0].y(), t[0].z()),
                                             Vec3(t[1].x(), t[1].y(), t[1].z()),
                                             Vec3(t[2].x(), t[2].y(), t[2].z()));
    const Vec3 d = c - p;
    const double d2 = d.squaredNorm();
    // One-sided: a triangle only pushes spheres whose centre is on its inner side.
    if (d2 >= r * r || d.dot((*normals)[index]) <= 0) return;
    const double dist = std::sqrt(d2);
    const Vec3 n = dist > 0 ? Vec3(d / dist) : (*normals)[index];
    auto to_world = [&](const Vec3& u) { return Vec3(cs * u.x() - sn * u.y(), sn * u.x() + cs * u.y(), u.z()); };
    out->push_back(RawContact{a, b, to_world(p), to_world(n), r - dist});
  }
};

class SphereDetector final : public CollisionDetector {
  struct PartBounds {
    double rho_min, z_lo, z_hi;  // m, nearest approach to the axis; axial extent (mill frame)
  };

 public:
  explicit SphereDetector(const MillModel& m) {
    for (const auto& part : m.parts) {
      parts_.push_back(std::make_unique<MeshBvh>(part.mesh));
      bounds_.push_back(part_bounds(part.mesh));
    }
    // Cell size: the largest diameter among bodies no larger than 1.5x the charge's
    // typical one; bigger bodies (an instrumented ball) are tested against all.
    std::vector<double> d;
    for (const auto& b : m.bodies) d.push_back(2 * b.radius);
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.empty() ? 1.0 : sorted[sorted.size() / 2];
    cell_ = 0;
    for (int i = 0; i < m.body_count(); ++i) {
      if (d[i] <= 1.5 * median) {
        small_.push_back(i);
        cell_ = std::max(cell_, d[i]);
      } else {
        large_.push_back(i);
      }
    }
    if (cell_ <= 0) cell_ = median > 0 ? median : 1.0;
  }

  void detect(const MillModel& m, const MillState& s, std::vector<RawContact>& out) override {
    sphere_pairs(m, s, out);
    large_pairs(m, s, out);
    mesh_pairs(m, s, out);
  }

 private:
  struct Packed {
    Vec3 x;
    double r;
    int id;
  };

  static void touch(const Packed& p, const Packed& q, std::vector<RawContact>& out) {
    const Vec3 d = p.x - q.x;
    const double d2 = d.squaredNorm(), rr = p.r + q.r;
    if (d2 >= rr * rr || d2 == 0) return;
    const bool p_first = p.id < q.id;
    const Packed& a = p_first ? p : q;
    const Packed& b = p_first ? q : p;
    const double dist = std::sqrt(d2);
    const Vec3 n = (p_first ? d : Vec3(-d)) / dist;
    const double depth = rr - dist;
    out.push_back(RawContact{a.id, b.id, b.x + n * (b.r - 0.5 * depth), n, depth});
  }

  static void touch(const MillModel& m, const MillState& s, int i, int j, std::vector<RawContact>& out) {
    const double ri = m.bodies[i].radius, rj = m.bodies[j].radius;
    const Vec3 d = s.x[i] - s.x[j];
    const double d2 = d.squaredNorm(), rr = ri + rj;
    if (d2 >= rr * rr || d2 == 0) return;
    const double dist = std::sqrt(d2);
    const Vec3 n = d / dist;
    const double depth = rr - dist;
    const int a = std::min(i, j), b = std::max(i, j);
    const Vec3 na = a == i ? n : Vec3(-n);
    // The midpoint of the overlap: each sphere deforms by half.
    out.push_back(RawContact{a, b, s.x[b] + na * (m.bodies[b].radius - 0.5 * depth), na, depth});
  }

  void sphere_pairs(const MillModel& m, const MillState& s, std::vector<RawContact>& out) {
    if (small_.size() < 2) return;
    Vec3 lo = s.x[small_[0]], hi = lo;
    for (int i : small_) {
      lo = lo.cwiseMin(s.x[i]);
      hi = hi.cwiseMax(s.x[i]);
    }
    double cell = cell_;
    int nx, ny, nz;
    // Bodies far outside the mill must not make the grid huge: coarsen instead.
    for (;;) {
      nx = static_cast<int>((hi.x() - lo.x()) / cell) + 1;
      ny = static_cast<int>((hi.y() - lo.y()) / cell) + 1;
      nz = static_cast<int>((hi.z() - lo.z()) / cell) + 1;
      if (static_cast<double>(nx) * ny * nz <= 64.0 * small_.size() + 4096) break;
      cell *= 2;
    }
    const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
    start_.assign(ncell + 1, 0);
    cell_of_.resize(small_.size());
    for (std::size_t k = 0; k < small_.size(); ++k) {
      const Vec3 u = (s.x[small_[k]] - lo) / cell;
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
      packed_[fill_[cell_of_[k]]++] = Packed{s.x[i], m.bodies[i].radius, i};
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

  void large_pairs(const MillModel& m, const MillState& s, std::vector<RawContact>& out) {
    for (std::size_t k = 0; k < large_.size(); ++k) {
      for (int j : small_) touch(m, s, large_[k], j, out);
      for (std::size_t l = k + 1; l < large_.size(); ++l) touch(m, s, large_[k], large_[l], out);
    }
  }

  // Nearest approach of a part to the mill axis (the 2D distance from the origin to
  // each triangle's projection on the cross-section) and its axial extent: most
  // of the charge is farther from the shell than this and skips the BVH walk.
  static PartBounds part_bounds(const TriangleMesh& mesh) {
    PartBounds b{1e300, 1e300, -1e300};
    auto seg = [](const Eigen::Vector2d& a, const Eigen::Vector2d& c) {
      const Eigen::Vector2d ac = c - a;
      const double l2 = ac.squaredNorm();
      const double t = l2 > 0 ? std::clamp(-a.dot(ac) / l2, 0.0, 1.0) : 0.0;
      return (a + t * ac).norm();
    };
    for (const auto& t : mesh.triangles) {
      Eigen::Vector2d p[3];
      for (int k = 0; k < 3; ++k) {
        const Vec3& v = mesh.vertices[t[k]];
        p[k] = Eigen::Vector2d(v.x(), v.y());
        b.z_lo = std::min(b.z_lo, v.z());
        b.z_hi = std::max(b.z_hi, v.z());
      }
      auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& w) { return u.x() * w.y() - u.y() * w.x(); };
      const double c0 = cross(p[1] - p[0], -p[0]), c1 = cross(p[2] - p[1], -p[1]), c2 = cross(p[0] - p[2], -p[2]);
      const bool inside = (c0 >= 0 && c1 >= 0 && c2 >= 0) || (c0 <= 0 && c1 <= 0 && c2 <= 0);
      const double d = inside ? 0.0 : std::min({seg(p[0], p[1]), seg(p[1], p[2]), seg(p[2], p[0])});
      b.rho_min = std::min(b.rho_min, d);
    }
    return b;
  }

  void mesh_pairs(const MillModel& m, const MillState& s, std::vector<RawContact>& out) {
    if (parts_.empty()) return;
    TriangleQuery query;
    query.cs = std::cos(s.mill_angle);
    query.sn = std::sin(s.mill_angle);
    query.out = &out;
    for (int i = 0; i < m.body_count(); ++i) {
      const Vec3& x = s.x[i];
      query.c = Vec3(query.cs * x.x() + query.sn * x.y(), -query.sn * x.x() + query.cs * x.y(), x.z());
      query.r = m.bodies[i].radius;
      query.a = i;
      const btVector3 lo(query.c.x() - query.r, query.c.y() - query.r, query.c.z() - query.r);
      const btVector3 hi(query.c.x() + query.r, query.c.y() + query.r, query.c.z() + query.r);
      const double rho = std::hypot(query.c.x(), query.c.y());
      for (std::size_t p = 0; p < parts_.size(); ++p) {
        const PartBounds& pb = bounds_[p];
        if (rho + query.r <= pb.rho_min || query.c.z() + query.r <= pb.z_lo || query.c.z() - query.r >= pb.z_hi) continue;
        query.b = -1 - static_cast<int>(p);
        query.normals = &parts_[p]->normals();
        parts_[p]->shape()->processAllTriangles(&query, lo, hi);
      }
    }
  }

  std::vector<std::unique_ptr<MeshBvh>> parts_;
  double cell_ = 0;
  std::vector<int> small_, large_;
  std::vector<std::size_t> start_, fill_, cell_of_;
  std::vector<Packed> packed_;
  std::vector<PartBounds> bounds_;
};

}  // namespace

std::unique_ptr<CollisionDetector> make_sphere_detector(const MillModel& m) {
  return std::make_unique<SphereDetector>(m);
}

std::unique_ptr<CollisionDetector> make_detector(const MillModel& m) {
  return m.backend == CollisionBackend::Spheres ? make_sphere_detector(m) : make_bullet_detector(m);
}

}  // namespace millsim
