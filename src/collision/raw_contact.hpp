#pragma once
// What a collision backend reports: one touching point of a pair, before the
// contact layer merges the points of one pair into one contact.
#include "core/types.hpp"

namespace millsim {

struct RawContact {
  int a = 0;           // body index
  int b = 0;           // body index > a, or -1 - part for a mesh part
  Vec3 point;          // m, world; on the mesh surface for mesh contacts
  Vec3 normal;         // unit, from b to a
  double depth = 0;    // m, > 0
  double weight = 0;   // in the merge's means; 0: the depth (a face's clipped polygon: depth x area share)
};

}  // namespace millsim
