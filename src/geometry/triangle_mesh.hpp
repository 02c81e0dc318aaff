#pragma once
// A plain indexed triangle mesh in metres. Winding is counter-clockwise seen
// from the side the charge is on, so the face normal points into the mill.
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace millsim {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;

  Vec3 normal(std::size_t t) const {
    const auto& f = triangles[t];
    return (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).normalized();
  }
  double area(std::size_t t) const {
    const auto& f = triangles[t];
    return 0.5 * (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).norm();
  }
};

}  // namespace millsim
