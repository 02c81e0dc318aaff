#include "sim/health_watch.hpp"

#include <cmath>
#include <cstdio>

#include "dynamics/energy.hpp"

namespace millsim {
namespace {

// Outside the hull: the centre beyond the shell radius, or beyond an end wall, by
// more than the body's own size (a body pressed into the liner is still inside).
bool outside(const MillModel& m, const BodyModel& b, const Vec3& x) {
  if (!(m.mill_radius > 0)) return false;
  const double r = std::hypot(x.x(), x.y());
  const double tol = b.bounding_radius();
  if (!std::isfinite(r) || r > m.mill_radius + tol) return true;
  return m.mill_length > 0 && (x.z() < -tol || x.z() > m.mill_length + tol);
}

}  // namespace

Health check_health(const MillModel& m, const MillState& s) {
  Health h;
  for (int i = 0; i < m.body_count(); ++i)
    if (outside(m, m.bodies[i], s.x[i]) || !s.x[i].allFinite()) ++h.escaped;
  for (const Contact& c : s.contacts) {
    double r = m.bodies[c.a].radius;
    if (c.b >= 0) r = std::min(r, m.bodies[c.b].radius);
    if (c.delta / r > h.worst_overlap) {
      h.worst_overlap = c.delta / r;
      h.worst_a = c.a;
      h.worst_b = c.b;
    }
  }
  const EnergyLedger& e = s.energy;
  const double scale = std::max({std::abs(e.work_in), e.dissipated(), std::abs(e.kinetic0) + std::abs(e.potential0), 1.0});
  const double b = balance_error(m, s);
  h.balance = std::isfinite(b) ? std::abs(b) / scale : INFINITY;
  return h;
}

std::string health_failure(const MillModel& m, const MillState& s, const Health& h) {
  char buf[512];
  if (h.escaped > kMaxEscaped) {
    int first = 0;
    for (int i = 0; i < m.body_count(); ++i)
      if (outside(m, m.bodies[i], s.x[i]) || !s.x[i].allFinite()) {
        first = i;
        break;
      }
    const Vec3& x = s.x[first];
    std::snprintf(buf, sizeof buf,
                  "t = %.4g s: %d bodies left the mill (body %d at r = %.4g m, z = %.4g m; mill.radius %.4g m, "
                  "mill.length %.4g m): check the mesh's scale and closure, mill.radius, the speed and gravity",
                  s.time, h.escaped, first, std::hypot(x.x(), x.y()), x.z(), m.mill_radius, m.mill_length);
    return buf;
  }
  if (h.worst_overlap > kMaxOverlap) {
    // Which pair: the soft springs usually give way under one heavy body.
    auto name = [&](int i) {
      const std::string& n = m.bodies[i].name;
      return "body " + std::to_string(i) + (n.empty() ? " (charge)" : " (" + n + ")");
    };
    std::string pair;
    if (h.worst_a >= 0)
      pair = " between " + name(h.worst_a) + " and " +
             (h.worst_b >= 0 ? name(h.worst_b) : "mill part " + m.parts[-1 - h.worst_b].name);
    std::snprintf(buf, sizeof buf,
                  "t = %.4g s: a contact%s overlaps by %.3g of the smaller radius (limit %.2g): the springs are too soft "
                  "for the loads, or dt too large",
                  s.time, pair.c_str(), h.worst_overlap, kMaxOverlap);
    return buf;
  }
  if (h.balance > kMaxBalance) {
    std::snprintf(buf, sizeof buf, "t = %.4g s: the energy balance is off by %.3g of the books' scale (limit %.0e)",
                  s.time, h.balance, kMaxBalance);
    return buf;
  }
  return "";
}

}  // namespace millsim
