#pragma once
// The one record every contact sub-model reads (after LAMMPS GRANULAR's shared
// contact geometry): computed once per contact from the current step's positions
// and velocities, so no sub-model recomputes geometry or sees a one-step lag.
#include "core/types.hpp"

namespace millsim {

struct ContactKinematics {
  Vec3 n = Vec3::Zero();      // unit normal, pointing from body b to body a
  double delta = 0;           // m, overlap (> 0 in contact)
  Vec3 ra = Vec3::Zero();     // m, contact point minus centre of a
  Vec3 rb = Vec3::Zero();     // m, contact point minus centre of b (or the mill axis foot)
  Vec3 v_rel = Vec3::Zero();  // m/s, velocity of a's material point relative to b's
  double vn = 0;              // m/s, v_rel . n (negative while approaching)
  Vec3 vt = Vec3::Zero();     // m/s, tangential part of v_rel
  Vec3 w_rel = Vec3::Zero();  // rad/s, omega_a - omega_b
  Vec3 w_b = Vec3::Zero();    // rad/s, omega_b (the mill's for a wall contact)
  bool wall = false;          // b is a mill part
  double m_eff = 0;           // kg, m_a m_b / (m_a + m_b); m_a against the mill
  double r_eff = 0;           // m, R_a R_b / (R_a + R_b); R_a against the mill
  double i_eff = 0;           // kg m^2, rolling inertia [1/(I_a+m_a R_a^2) + 1/(I_b+m_b R_b^2)]^-1
  double dt = 0;              // s
};

// A spring stored in last step's tangent plane, turned into the current one with its
// length kept: the contact rotated, the spring did not stretch.
inline Vec3 into_tangent_plane(const Vec3& v, const Vec3& n) {
  const double len = v.norm();
  if (len == 0) return v;
  const Vec3 t = v - v.dot(n) * n;
  const double l2 = t.norm();
  return l2 > 0 ? Vec3(t * (len / l2)) : Vec3::Zero();
}

// Whether sqrt(mag2) <= cap is certain without the root: below the band, mag2 < cap^2
// exactly, so the rounded root cannot exceed cap. Most contacts of a charge stick, and
// for them the Coulomb test then costs no root; inside the band (or for NaN) the caller
// takes the root and decides as before, so the result is the same to the bit.
inline bool surely_within(double mag2, double cap) { return mag2 < cap * cap * (1 - 0x1p-50); }

// Per-contact memory, carried from step to step while the bodies touch.
struct ContactHistory {
  Vec3 xi = Vec3::Zero();  // m, tangential spring elongation (lies in the tangent plane)
  Vec3 mr = Vec3::Zero();  // N m, rolling spring moment on a (epsd model)
};

// What the sub-models produce. Forces and moments act on a; b receives -f at its
// contact point and the moments mb_t, -m_roll (the torque model may break the pairing).
//
// The energy fields are each sub-model's own account of the work its force takes
// from the relative motion, -(f_n v_n + f_t . v_t + m_roll . w_rel), split in two
// closed forms (docs/equations.md, Energy books): what goes into its spring (p_*)
// and what its dashpot, slip or rolling mechanism dissipates (d_*). The books sum
// d_*; the balance then checks the split against the bodies' actual motion.
struct ContactForces {
  double fn = 0;             // N, normal force along n (positive pushes a away from b)
  Vec3 ft = Vec3::Zero();    // N, tangential force on a
  Vec3 ma_t = Vec3::Zero();  // N m, moment on a from the tangential force
  Vec3 mb_t = Vec3::Zero();  // N m, moment on b from the tangential force
  Vec3 m_roll = Vec3::Zero();  // N m, rolling-resistance moment on a
  double e_n = 0, e_t = 0, e_r = 0;  // J, elastic energy held by the normal, tangential, rolling springs
  double p_n = 0, p_t = 0, p_r = 0;  // W, rate of work into each spring
  double d_n = 0, d_t = 0, d_r = 0;  // W, dissipated by each mechanism this step
  double lost_t = 0, lost_r = 0;     // J, spring energy a law discarded without work (projection)
  bool sliding = false;
  // W that heats the two bodies (before the thermal share) by the sub-models' books;
  // the force stage adds the torque model's line, which no sub-model sees.
  double heat(double dt) const { return d_n + d_t + d_r + (lost_t + lost_r) / dt; }
};

}  // namespace millsim
