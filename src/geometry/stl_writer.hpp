#pragma once
// Binary STL export of a TriangleMesh (float32, little-endian, per-facet
// normals from the winding), for meshes other tools and our loader read back.
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace millsim {

// Writes `path + ".tmp"` and renames it over `path`, so a reader never sees a
// half-written file. Throws std::runtime_error naming the path on failure.
void write_stl(const TriangleMesh& mesh, const std::string& path, const std::string& solid_name);

}  // namespace millsim
