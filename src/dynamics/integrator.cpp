// Stage 3: kick with this step's forces and moments, then drift.
//   v <- v + dt (F/m + g),  x <- x + dt v                      (symplectic Euler)
//   pi <- pi + dt R^T M,    free rotation of (pi, q) over dt    (kick, then drift)
// The step-average velocities of the kick are kept: with them the work of the
// contact forces equals the kinetic energy change of the kick exactly.
#include "dynamics/rigid_rotation.hpp"
#include "dynamics/stages.hpp"

namespace millsim {

void integrate(const MillModel& m, MillState& s, Workspace& ws) {
  const double dt = m.dt;
  for (int i = 0; i < m.body_count(); ++i) {
    const BodyModel& b = m.bodies[i];
    const Vec3 f = ws.f_n[i] + ws.f_t[i];
    const Vec3 torque = ws.m_n[i] + ws.m_t[i] + ws.m_r[i];
    const Vec3 v0 = s.v[i];
    s.v[i] += dt * (f / b.mass + m.gravity);
    s.x[i] += dt * s.v[i];
    ws.v_mid[i] = 0.5 * (v0 + s.v[i]);

    const Mat3 R = s.q[i].toRotationMatrix();
    Vec3 pi = b.principal.cwiseProduct(R.transpose() * s.w[i]);
    const Vec3 w0 = s.w[i];
    pi += dt * (R.transpose() * torque);
    ws.w_mid[i] = 0.5 * (w0 + R * pi.cwiseQuotient(b.principal));
    free_rotation(b.principal, dt, pi, s.q[i]);
    s.w[i] = s.q[i].toRotationMatrix() * pi.cwiseQuotient(b.principal);
  }
  ws.mill_omega_mid = 0.5 * (m.drive.omega_at(s.time) + m.drive.omega_at(s.time + dt));
}

}  // namespace millsim
