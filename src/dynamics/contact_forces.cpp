// Stage 2: for each contact, the shared kinematics record, the history carried
// from the last step, the contact law, and the forces and moments booked on
// both bodies (split by sub-model for the energy books), on the mill as a whole
// and on each of its parts.
#include "dynamics/stages.hpp"

namespace millsim {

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
  for (auto& p : ws.parts) p = Workspace::PartLoad{};
  ws.e_n = ws.e_t = ws.e_r = 0;
  ws.books = Workspace::StepBooks{};
  const Vec3 w_mill = Vec3(0, 0, s.mill_omega);
  match_history(m, s, ws);

  for (std::size_t ci = 0; ci < s.contacts.size(); ++ci) {
    Contact& c = s.contacts[ci];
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

    const int e = c.b >= 0 ? take_pair_history(s.history[c.a], c.b) : ws.match[ci];
    ContactHistory h = e >= 0 ? s.history[c.a][e].h : ContactHistory{};
    c.f = ContactForces{};
    m.law->evaluate(m.pair(A.material, mat_b), k, h, c.f);
    ws.next_history[c.a].push_back(HistoryEntry{c.b, c.normal, h, c.f.e_t, c.f.e_r, false});

    const ContactForces& f = c.f;
    const Vec3 fn = f.fn * k.n;
    ws.f_n[c.a] += fn;
    ws.f_t[c.a] += f.ft;
    ws.m_n[c.a] += k.ra.cross(fn);
    ws.m_t[c.a] += f.ma_t;
    ws.m_r[c.a] += f.m_roll;
    // The tangential law dissipates at the full slip velocity, whose spin part is
    // R x f_t . w; a torque model that puts other moments on the bodies withholds
    // (or adds) the difference. What heats the bodies is what they actually lose.
    const double d_torque = (k.ra.cross(f.ft) - f.ma_t).dot(s.w[c.a]) + (-k.rb.cross(f.ft) - f.mb_t).dot(wb);
    const double heat = f.heat(m.dt) + d_torque;
    ws.power[c.a] += heat;
    if (c.b >= 0) {
      ws.f_n[c.b] -= fn;
      ws.f_t[c.b] -= f.ft;
      ws.m_n[c.b] -= k.rb.cross(fn);
      ws.m_t[c.b] += f.mb_t;
      ws.m_r[c.b] -= f.m_roll;
      ws.power[c.b] += heat;
    } else {
      const Vec3 mn = -k.rb.cross(fn);
      ws.mill_m_n += mn;
      ws.mill_m_t += f.mb_t;
      ws.mill_m_r -= f.m_roll;
      Workspace::PartLoad& part = ws.parts[-1 - c.b];
      part.force -= fn + f.ft;
      part.moment += mn + f.mb_t - f.m_roll;
    }
    ws.e_n += f.e_n;
    ws.e_t += f.e_t;
    ws.e_r += f.e_r;

    Workspace::StepBooks& b = ws.books;
    b.spring_power += f.p_n + f.p_t + f.p_r;
    b.d_n += f.d_n;
    b.d_t += f.d_t;
    b.d_r += f.d_r;
    b.lost_t += f.lost_t;
    b.lost_r += f.lost_r;
    b.d_torque += d_torque;
  }
  // Springs of last step's contacts that no contact continued let go of their energy.
  for (std::size_t i = 0; i < n; ++i)
    for (const HistoryEntry& e : s.history[i]) {
      if (e.taken) continue;
      ws.books.lost_t += e.e_t;
      ws.books.lost_r += e.e_r;
      const double heat = (e.e_t + e.e_r) / m.dt;
      ws.power[i] += heat;
      if (e.b >= 0) ws.power[e.b] += heat;
    }
  s.history.swap(ws.next_history);
  // The motor holds the speed law against the charge: its torque cancels the contact moments.
  s.mill_torque = -(ws.mill_m_n + ws.mill_m_t + ws.mill_m_r).z();
}

}  // namespace millsim
