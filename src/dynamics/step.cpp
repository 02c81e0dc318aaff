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

struct Tick {
  const MillModel& m;
  MillState& s;
  Workspace& ws;
  double layer = 0;  // s spent in the contact layer, inside Bullet's tick
};

// The project's contact layer, run by Bullet at the start of its tick (the world's
// pre-tick callback): contacts at (x^n, v^n), their forces, handed to the bodies.
void contact_layer(void* user) {
  Tick& k = *static_cast<Tick*>(user);
  auto t = Clock::now();
  const auto t0 = t;
  detect_contacts(k.m, k.s, k.ws);
  k.ws.times.detect += since(t);
  compute_contact_forces(k.m, k.s, k.ws);
  hand_forces_to_bullet(k.m, k.s, k.ws);
  k.ws.times.forces += since(t);
  k.layer = std::chrono::duration<double>(t - t0).count();
}

}  // namespace

// One step: the mill's pose at t^n, then Bullet's tick (the contact layer as its
// pre-tick callback, then its semi-implicit Euler), then the state and the books.
void step(const MillModel& m, MillState& s, Workspace& ws) {
  auto t = Clock::now();
  s.mill_angle = m.drive.angle_at(s.time);  // the mill's pose and speed at t^n
  s.mill_omega = m.drive.omega_at(s.time);

  Tick k{m, s, ws};
  ws.world->tick(m, s, &contact_layer, &k);  // detect, forces, hand over; Bullet integrates into s
  book_free_rotation(m, s, ws);
  ws.times.integrate += since(t) - k.layer;
  account_energy(m, s, ws);
  ws.times.account += since(t);

  ++s.step;
  s.time = -m.settle_time + static_cast<double>(s.step) * m.dt;  // no drift from summing dt
  s.mill_angle = m.drive.angle_at(s.time);
  s.mill_omega = m.drive.omega_at(s.time);
}

}  // namespace millsim
