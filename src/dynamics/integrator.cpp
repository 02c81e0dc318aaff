// Stage 3: kick with this step's forces and moments, then drift.
//   v <- v + dt (F/m + g),  x <- x + dt v                      (symplectic Euler)
//   pi <- pi + dt R^T M,    free rotation of (pi, q) over dt    (kick, then drift)
// The energy books take the work of the forces at the start-of-step velocities
// (the ones the contact laws saw); the kinetic and potential energy of the step
// differ from it by a closed form, booked here as the integrator's kick term:
//   translation  dt^2/(2m) (|F|^2 - m^2 |g|^2)
//   rotation     dt^2/2 M_b . I^-1 M_b  plus the free-rotation splitting's own change.
// Planar mode keeps the in-plane force and the z moment only (the constraint's reaction
// takes the rest), and turns each body about the fixed world z axis, exactly:
//   w_z <- w_z + dt M_z / I_zz,  q <- rot_z(dt w_z) q,  kick dt^2/2 M_z^2 / I_zz,
// I_zz = e_z . I_world e_z, which a turn about z leaves unchanged.
#include "dynamics/rigid_rotation.hpp"
#include "dynamics/stages.hpp"

namespace millsim {
namespace {

double spin_energy(const Vec3& principal, const Vec3& pi) { return 0.5 * pi.dot(pi.cwiseQuotient(principal)); }

}  // namespace

namespace {

void integrate_planar(const MillModel& m, MillState& s, Workspace& ws) {
  const double dt = m.dt;
  const double g2 = m.gravity.squaredNorm();
  double kick = 0;
  for (int i = 0; i < m.body_count(); ++i) {
    const BodyModel& b = m.bodies[i];
    Vec3 f = ws.f_n[i] + ws.f_t[i];
    f.z() = 0;
    const double torque_z = (ws.m_n[i] + ws.m_t[i] + ws.m_r[i]).z();
    s.v[i] += dt * (f / b.mass + m.gravity);
    s.v[i].z() = 0;
    s.x[i] += dt * s.v[i];
    kick += 0.5 * dt * dt * (f.squaredNorm() / b.mass - b.mass * g2);

    const Vec3 ez_p = s.q[i].conjugate() * Vec3::UnitZ();  // world z in principal axes
    const double izz = ez_p.dot(b.principal.cwiseProduct(ez_p));
    const double wz = s.w[i].z() + dt * torque_z / izz;
    kick += 0.5 * dt * dt * torque_z * torque_z / izz;
    s.q[i] = (Quat(Eigen::AngleAxisd(dt * wz, Vec3::UnitZ())) * s.q[i]).normalized();
    s.w[i] = Vec3(0, 0, wz);
  }
  ws.books.kick = kick;
}

}  // namespace

void integrate(const MillModel& m, MillState& s, Workspace& ws) {
  if (m.planar) return integrate_planar(m, s, ws);
  const double dt = m.dt;
  const double g2 = m.gravity.squaredNorm();
  double kick = 0;
  for (int i = 0; i < m.body_count(); ++i) {
    const BodyModel& b = m.bodies[i];
    const Vec3 f = ws.f_n[i] + ws.f_t[i];
    const Vec3 torque = ws.m_n[i] + ws.m_t[i] + ws.m_r[i];
    s.v[i] += dt * (f / b.mass + m.gravity);
    s.x[i] += dt * s.v[i];
    kick += 0.5 * dt * dt * (f.squaredNorm() / b.mass - b.mass * g2);

    const Mat3 R = s.q[i].toRotationMatrix();
    Vec3 pi = b.principal.cwiseProduct(R.transpose() * s.w[i]);
    const Vec3 mb = R.transpose() * torque;
    kick += 0.5 * dt * dt * mb.dot(mb.cwiseQuotient(b.principal));
    pi += dt * mb;
    const double spin_before = spin_energy(b.principal, pi);
    free_rotation(b.principal, dt, pi, s.q[i]);
    kick += spin_energy(b.principal, pi) - spin_before;  // 0 for spheres; bounded for the splitting
    s.w[i] = s.q[i].toRotationMatrix() * pi.cwiseQuotient(b.principal);
  }
  ws.books.kick = kick;
}

}  // namespace millsim
