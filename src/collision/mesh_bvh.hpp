#pragma once
// A mill mesh part held as Bullet's quantised BVH (btBvhTriangleMeshShape), in
// the mill frame. Internal to collision/: nothing outside this folder sees Bullet.
#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace millsim {

class MeshBvh {
 public:
  explicit MeshBvh(const TriangleMesh& mesh);
  btBvhTriangleMeshShape* shape() { return shape_.get(); }
  const std::vector<Vec3>& normals() const { return normals_; }

 private:
  std::vector<int> indices_;
  std::vector<btScalar> vertices_;
  std::vector<Vec3> normals_;
  std::unique_ptr<btTriangleIndexVertexArray> array_;
  std::unique_ptr<btBvhTriangleMeshShape> shape_;
};

}  // namespace millsim
