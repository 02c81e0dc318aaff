#pragma once
// Free rotation of a rigid body over one step, in principal axes.
#include "core/types.hpp"

namespace millsim {

// Advances body-frame angular momentum pi and attitude q (principal -> world) by
// the torque-free flow over h. Isotropic bodies (spheres) rotate exactly about
// omega; others use the symmetric splitting of Dullweber, Leimkuhler and
// McLachlan (1997): rotations about principal axes 1,2,3,2,1 with steps
// h/2,h/2,h,h/2,h/2 -- symplectic, time-reversible, and it keeps |pi| exactly,
// so the gyroscopic term is in the flow rather than an explicit add-on.
void free_rotation(const Vec3& inertia, double h, Vec3& pi, Quat& q);

}  // namespace millsim
