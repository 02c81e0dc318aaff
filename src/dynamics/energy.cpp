#include "dynamics/energy.hpp"

namespace millsim {

double kinetic_translational(const MillModel& m, const MillState& s) {
  double e = 0;
  for (int i = 0; i < m.body_count(); ++i) e += 0.5 * m.bodies[i].mass * s.v[i].squaredNorm();
  return e;
}

double kinetic_rotational(const MillModel& m, const MillState& s) {
  double e = 0;
  for (int i = 0; i < m.body_count(); ++i) {
    const Vec3 wp = s.q[i].conjugate() * s.w[i];
    e += 0.5 * wp.dot(m.bodies[i].principal.cwiseProduct(wp));
  }
  return e;
}

double potential(const MillModel& m, const MillState& s) {
  double e = 0;
  for (int i = 0; i < m.body_count(); ++i) e -= m.bodies[i].mass * m.gravity.dot(s.x[i] - m.pe_origin);
  return e;
}

double balance_error(const MillModel& m, const MillState& s) {
  const EnergyLedger& e = s.energy;
  const double mech = kinetic_translational(m, s) + kinetic_rotational(m, s) + potential(m, s);
  return e.work_in - (mech - e.kinetic0 - e.potential0 + e.elastic() - e.elastic0 + e.dissipated() + e.diss_torque +
                      e.integrator());
}

}  // namespace millsim
