#pragma once
// Reading user-supplied mill meshes (STL, OBJ, PLY, ... through assimp) and
// checking they are wound the way the contact code assumes.
#include <string>

#include "core/types.hpp"
#include "geometry/triangle_mesh.hpp"

namespace millsim {

// All meshes of the file merged into one, positions times `scale` (file units
// to metres), vertices with identical positions shared, winding as in the
// file. `what` names where the path came from (e.g. "scenes/lab-3d.toml:
// mill.parts[0].mesh") and starts every InputError message. Nothing is
// dropped silently: a non-finite vertex (named by its index and values), a
// face that is not a triangle, and a degenerate face (two corners at the same
// position, or no area) are refused, naming the face by its index.
TriangleMesh load_mesh(const std::string& path, double scale, const std::string& what);

// A mesh wound inside out makes every contact push bodies out of the mill, so
// reject it early: throws InputError when more than half of the area faces
// away from `interior_point`, or when the mesh has no area at all.
void validate_inward(const TriangleMesh& mesh, const Vec3& interior_point, const std::string& what);

}  // namespace millsim
