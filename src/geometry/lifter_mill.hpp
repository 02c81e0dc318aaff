#pragma once
// Parametric geometry of the lab mill: a polygonal shell with prismatic
// lifters and two flat end walls, all wound so normals point into the mill.
//
// Frame: mill axis = z through the origin, mill spans z in [0, length],
// back wall at z = 0, front wall at z = length. The mill turns
// counter-clockwise seen from +z, so a lifter's leading face is the one that
// faces +theta (theta measured from +x toward +y).
#include "geometry/triangle_mesh.hpp"

namespace millsim {

struct LifterMillParams {
  double inner_radius = 0.762;   // m, shell vertices lie exactly on it
  double length = 0.3048;        // m, along z
  int lifters = 12;              // evenly spaced; 0 = smooth shell
  double lifter_height = 0.04;   // m, radial depth of the apex below the shell
  double lifter_base = 0.16;     // m, arc length from leading to trailing foot
  double lifter_angle_deg = 0;   // leading face vs the inward radial at its foot
                                 // (0 = radial face, 75 = a 15 deg ramp)
  int segments = 360;            // facets around the shell and the end walls
  double first_lifter_deg = 0;   // polar angle of lifter 0's leading foot
  bool fan_walls = false;        // end walls as fans of `segments` slivers from the axis (CAD style), not a grid
};

struct MillParts {
  // Triangle order is part of the contract (tests and colouring rely on it):
  // 2*segments cylinder triangles (facet i spans polar angles i..i+1 steps),
  // then per lifter k: 2 leading-face triangles, 2 trailing-face triangles.
  TriangleMesh shell;
  TriangleMesh back;   // disk at z = 0, normal +z: a grid of ~0.1 m cells, or a fan of `segments` slivers
  TriangleMesh front;  // disk at z = length, normal -z
};

// Throws InputError naming the offending parameter when the geometry cannot
// be built as described (including a leading face that never reaches the
// apex radius, or an apex that falls outside the lifter's feet).
MillParts make_lifter_mill(const LifterMillParams& p);

}  // namespace millsim
