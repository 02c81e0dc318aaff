#include "dynamics/workspace.hpp"

namespace millsim {

Workspace::Workspace(const MillModel& m)
    : world(std::make_unique<BulletWorld>(m)), detector(make_detector(m)) {
  const std::size_t n = m.bodies.size();
  next_history.reset(n);
  kin.resize(n);
  force.assign(n, Vec3::Zero());
  moment = force;
  world->force = force.data();  // read in place by each tick; neither array is resized after this
  world->moment = moment.data();
  parts.resize(m.parts.size());
  power.assign(n, 0.0);
  for (const auto& b : m.bodies) hot.push_back(BodyHot{b.mass, b.radius, b.rolling_inertia, b.material});
  for (int i = 0; i < m.body_count(); ++i) {
    isotropic.push_back(m.bodies[i].isotropic());
    ball_inertia.push_back(m.bodies[i].principal.x());
    if (!isotropic.back() && !m.planar) asymmetric.push_back(i);
  }
  spin_after_kick.assign(n, 0.0);
}

}  // namespace millsim
