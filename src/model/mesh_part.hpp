#pragma once
// One static triangle mesh of the mill (shell with lifters, an end wall), in the mill frame.
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace millsim {

struct MeshPart {
  std::string name;
  TriangleMesh mesh;  // mill frame, metres, normals into the mill
  int material = 0;
};

}  // namespace millsim
