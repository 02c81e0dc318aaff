#include "dynamics/workspace.hpp"

namespace millsim {

Workspace::Workspace(const MillModel& m) : detector(make_detector(m)) {
  const std::size_t n = m.bodies.size();
  next_history.resize(n);
  f_n.assign(n, Vec3::Zero());
  f_t = m_n = m_t = m_r = f_n;
  parts.resize(m.parts.size());
  power.assign(n, 0.0);
  for (const auto& b : m.bodies) hot.push_back(BodyHot{b.mass, b.radius, b.rolling_inertia, b.material});
}

}  // namespace millsim
