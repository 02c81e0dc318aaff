#include "collision/mesh_bvh.hpp"

namespace millsim {

MeshBvh::MeshBvh(const TriangleMesh& mesh) {
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) vertices_.push_back(v[k]);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) indices_.push_back(mesh.triangles[t][k]);
    normals_.push_back(mesh.normal(t));
  }
  array_ = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(mesh.triangles.size()), indices_.data(), 3 * static_cast<int>(sizeof(int)),
      static_cast<int>(mesh.vertices.size()), vertices_.data(), 3 * static_cast<int>(sizeof(btScalar)));
  shape_ = std::make_unique<btBvhTriangleMeshShape>(array_.get(), true, true);
  // Triangles are used as they are: a margin would move the liner surface.
  shape_->setMargin(0);
}

}  // namespace millsim
