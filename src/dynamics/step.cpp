#include "dynamics/step.hpp"

#include <chrono>

#include "dynamics/stages.hpp"

namespace millsim {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double d = std::chrono::duration<double>(now - t).count();
  t = now;
  return d;
}

}  // namespace

// Symplectic Euler on the contact forces of the current geometry:
// forces at (x^n, v^n), then v^{n+1} = v^n + dt F/m, x^{n+1} = x^n + dt v^{n+1}.
void step(const MillModel& m, MillState& s, Workspace& ws) {
  auto t = Clock::now();
  s.mill_angle = m.drive.angle_at(s.time);  // the mill's pose and speed at t^n
  s.mill_omega = m.drive.omega_at(s.time);

  detect_contacts(m, s, ws);
  ws.times.detect += since(t);
  compute_contact_forces(m, s, ws);
  ws.times.forces += since(t);
  integrate(m, s, ws);
  ws.times.integrate += since(t);
  account_energy(m, s, ws);
  ws.times.account += since(t);

  ++s.step;
  s.time = -m.settle_time + static_cast<double>(s.step) * m.dt;  // no drift from summing dt
  s.mill_angle = m.drive.angle_at(s.time);
  s.mill_omega = m.drive.omega_at(s.time);
}

}  // namespace millsim
