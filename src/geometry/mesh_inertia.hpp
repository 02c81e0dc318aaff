#pragma once
// Mass properties of a closed triangle mesh of uniform density, by the divergence
// theorem over the tetrahedra that each face makes with the origin (Tonon 2004,
// J. Math. Stat. 1(1)): exact for any closed, consistently wound polyhedron.
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace millsim {

struct MeshMass {
  double volume = 0;              // m^3
  Vec3 centroid = Vec3::Zero();   // m, mesh frame
  Mat3 inertia = Mat3::Zero();    // kg m^2 per kg/m^3 of density, about the centroid, mesh frame
};

// Throws InputError("WHAT: ...") when the mesh encloses no volume or is wound
// inward (negative volume), since either would give a body no mass.
MeshMass mesh_mass(const TriangleMesh& mesh, const std::string& what);

}  // namespace millsim
