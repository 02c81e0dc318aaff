#include "collision/liner_part.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace millsim {
namespace {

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

}  // namespace

LinerPart make_liner_part(const TriangleMesh& mesh) {
  LinerPart part;
  part.bvh = std::make_unique<MeshBvh>(mesh);
  for (const auto& t : mesh.triangles)
    part.triangles.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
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

bool LinerPart::may_touch(const Vec3& c, double reach) const {
  return std::hypot(c.x(), c.y()) + reach > rho_min && c.z() + reach > z_lo && c.z() - reach < z_hi;
}

}  // namespace millsim
