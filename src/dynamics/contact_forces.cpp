// Stage 2: for each contact, the shared kinematics record, the history carried
// from the last step, the contact law, and the forces and moments booked on
// both bodies (split by sub-model for the energy books).
#include "dynamics/stages.hpp"

namespace millsim {
namespace {

// Mesh contacts keep their history while the normal turns less than this between
// steps: a ball rolling from one facet of the liner to the next keeps its spring.
constexpr double kHistoryMatchCos = 0.9848;  // cos(10 deg)

ContactHistory take_history(const std::vector<HistoryEntry>& prev, const Contact& c) {
  const HistoryEntry* best = nullptr;
  double best_dot = kHistoryMatchCos;
  for (const HistoryEntry& e : prev) {
    if (e.b != c.b) continue;
    if (c.b >= 0) return e.h;  // a body pair has a single contact
    const double d = e.normal.dot(c.normal);
    if (d >= best_dot) {
      best_dot = d;
      best = &e;
    }
  }
  return best ? best->h : ContactHistory{};
}

}  // namespace

void compute_contact_forces(const MillModel& m, MillState& s, Workspace& ws) {
  const std::size_t n = m.bodies.size();
  for (std::size_t i = 0; i < n; ++i) {
    ws.f_n[i].setZero();
    ws.f_t[i].setZero();
    ws.m_n[i].setZero();
    ws.m_t[i].setZero();
    ws.m_r[i].setZero();
    ws.power[i] = 0;
    ws.next_history[i].clear();
  }
  ws.mill_m_n.setZero();
  ws.mill_m_t.setZero();
  ws.mill_m_r.setZero();
  ws.e_n = ws.e_t = ws.e_r = 0;
  const Vec3 w_mill = Vec3(0, 0, s.mill_omega);

  for (Contact& c : s.contacts) {
    const Workspace::BodyHot& A = ws.hot[c.a];
    ContactKinematics k;
    k.n = c.normal;
    k.delta = c.delta;
    k.dt = m.dt;
    k.ra = c.point - s.x[c.a];
    const Vec3 va = s.v[c.a] + s.w[c.a].cross(k.ra);
    Vec3 vb, wb;
    int mat_b;
    if (c.b >= 0) {
      const Workspace::BodyHot& B = ws.hot[c.b];
      k.rb = c.point - s.x[c.b];
      vb = s.v[c.b] + s.w[c.b].cross(k.rb);
      wb = s.w[c.b];
      k.m_eff = A.mass * B.mass / (A.mass + B.mass);
      k.r_eff = A.radius * B.radius / (A.radius + B.radius);
      k.i_eff = 1.0 / (1.0 / A.rolling_inertia + 1.0 / B.rolling_inertia);
      mat_b = B.material;
    } else {
      // The liner's true surface velocity omega x r at the contact point.
      k.rb = c.point;
      vb = w_mill.cross(c.point);
      wb = w_mill;
      k.m_eff = A.mass;
      k.r_eff = A.radius;
      k.i_eff = A.rolling_inertia;
      mat_b = m.parts[-1 - c.b].material;
    }
    k.v_rel = va - vb;
    k.vn = k.v_rel.dot(k.n);
    k.vt = k.v_rel - k.vn * k.n;
    k.w_rel = s.w[c.a] - wb;
    k.w_b = wb;
    k.wall = c.b < 0;

    ContactHistory h = take_history(s.history[c.a], c);
    c.f = ContactForces{};
    m.law->evaluate(m.pair(A.material, mat_b), k, h, c.f);
    ws.next_history[c.a].push_back(HistoryEntry{c.b, c.normal, h});

    const Vec3 fn = c.f.fn * k.n;
    ws.f_n[c.a] += fn;
    ws.f_t[c.a] += c.f.ft;
    ws.m_n[c.a] += k.ra.cross(fn);
    ws.m_t[c.a] += c.f.ma_t;
    ws.m_r[c.a] += c.f.m_roll;
    ws.power[c.a] += c.f.power;
    if (c.b >= 0) {
      ws.f_n[c.b] -= fn;
      ws.f_t[c.b] -= c.f.ft;
      ws.m_n[c.b] -= k.rb.cross(fn);
      ws.m_t[c.b] += c.f.mb_t;
      ws.m_r[c.b] -= c.f.m_roll;
      ws.power[c.b] += c.f.power;
    } else {
      ws.mill_m_n -= k.rb.cross(fn);
      ws.mill_m_t += c.f.mb_t;
      ws.mill_m_r -= c.f.m_roll;
    }
    ws.e_n += c.f.e_n;
    ws.e_t += c.f.e_t;
    ws.e_r += c.f.e_r;
  }
  s.history.swap(ws.next_history);
  // The motor holds the speed law against the charge: its torque cancels the contact moments.
  s.mill_torque = -(ws.mill_m_n + ws.mill_m_t + ws.mill_m_r).z();
}

}  // namespace millsim
