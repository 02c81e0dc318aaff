// Stage 3: Bullet integrates. Its discrete world, with no constraints, is
// semi-implicit (symplectic) Euler on the forces handed to it:
//   v <- v + dt (F/m + g),   x <- x + dt v
//   w <- w + dt I_w^-1 M (+ the implicit gyroscopic step, asymmetric bodies only),
//   q <- exp(dt w) q
// with I_w = R diag(I) R^T at the start of the step (docs/equations.md, Integration).
// The energy books take the forces' work at the start-of-step velocities (the ones
// the contact laws saw); the step's kinetic and potential energy differ from it by
//   translation  dt^2/(2m) (|F|^2 - m^2 |g|^2)                      (closed form)
//   rotation     dt^2/2 M . I_w^-1 M                                (closed form)
//                + the free rotation's own change (gyroscopic step, attitude), measured
// booked here as the integrator's kick term. For spheres the last line is zero.
// Planar mode keeps the in-plane force and the z moment only (the constraint's reaction
// takes the rest): w_z <- w_z + dt M_z / I_zz, kick dt^2/2 M_z^2 / I_zz,
// I_zz = e_z . I_w e_z, which a turn about z leaves unchanged.
#include "dynamics/bullet_world.hpp"
#include "dynamics/stages.hpp"

namespace millsim {
namespace {

double spin_energy(const BodyModel& b, const Quat& q, const Vec3& w) {
  const Vec3 wp = q.conjugate() * w;
  return 0.5 * wp.dot(b.principal.cwiseProduct(wp));
}

}  // namespace

// Called by the force stage in its last pass over the bodies, block by block, as each
// block's loads are final: the loads are then still in cache, and a pass of its own
// over every body's loads (and a fork of the threads) is saved.
double kick_of_bodies(const MillModel& m, const MillState& s, Workspace& ws, std::size_t i0, std::size_t i1) {
  const double dt = m.dt;
  const double g2 = m.gravity.squaredNorm();
  double kick = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    Vec3 f = ws.force[i];
    const Vec3& torque = ws.moment[i];
    if (m.planar) f.z() = 0;
    const double mass = ws.hot[i].mass;  // the packed copy: the 300-byte BodyModel is cold
    kick += 0.5 * dt * dt * (f.squaredNorm() / mass - mass * g2);
    if (!m.planar && ws.isotropic[i]) {
      kick += 0.5 * dt * dt * torque.squaredNorm() / ws.ball_inertia[i];
      continue;
    }
    const BodyModel& b = m.bodies[i];
    if (m.planar) {
      const Vec3 ez_p = s.q[i].conjugate() * Vec3::UnitZ();
      const double izz = ez_p.dot(b.principal.cwiseProduct(ez_p));
      kick += 0.5 * dt * dt * torque.z() * torque.z() / izz;
      continue;
    }
    const Vec3 mb = s.q[i].conjugate() * torque;  // principal frame
    kick += 0.5 * dt * dt * mb.dot(mb.cwiseQuotient(b.principal));
    // The spin energy right after the torque's kick, against which book_free_rotation()
    // measures what the free rotation itself changed.
    const Vec3 wp = s.q[i].conjugate() * s.w[i] + dt * mb.cwiseQuotient(b.principal);
    ws.spin_after_kick[i] = 0.5 * wp.dot(b.principal.cwiseProduct(wp));
  }
  return kick;
}

void hand_forces_to_bullet(const MillModel&, const MillState&, Workspace& ws) {
  // The blocks' partial sums (kick_of_bodies), added in block order (core/parallel.hpp).
  double kick = 0;
  for (double k : ws.kick_sums) kick += k;
  ws.books.kick = kick;
}

void book_free_rotation(const MillModel& m, const MillState& s, Workspace& ws) {
  for (const int i : ws.asymmetric) ws.books.kick += spin_energy(m.bodies[i], s.q[i], s.w[i]) - ws.spin_after_kick[i];
}

}  // namespace millsim
