#pragma once
// What the analytic backend keeps of one mesh part: its BVH (the neighbour
// list's candidate search), its triangles and normals side by side (the per-step
// tests read them by index), the ridges a cylinder can touch, and the bounds that
// let most of the charge skip the part without walking its tree.
#include <array>
#include <memory>
#include <vector>

#include "collision/mesh_bvh.hpp"

namespace millsim {

// A ridge of a mesh part seen from the charge (a lifter's apex): where a cylinder's
// side can touch without either face's test seeing it.
struct ConvexEdge {
  Vec3 e0, e1, na, nb;
};

struct LinerPart {
  std::unique_ptr<MeshBvh> bvh;
  std::vector<std::array<Vec3, 3>> triangles;  // mill frame
  double rho_min = 0, z_lo = 0, z_hi = 0;      // m, nearest approach to the axis; axial extent
  std::vector<std::vector<ConvexEdge>> edges;  // per triangle, each ridge listed once

  // False when nothing within `reach` of the mill-frame point c can touch the part.
  bool may_touch(const Vec3& c, double reach) const;
};

LinerPart make_liner_part(const TriangleMesh& mesh);

}  // namespace millsim
