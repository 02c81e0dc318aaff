// Stage 2: for each contact, the shared kinematics record, the history carried
// from the last step, the contact law, and the forces and moments booked on
// both bodies, on the mill as a whole and on each of its parts. The law sees
// eight contacts at a time (ContactLaw::evaluate_batch: a fused kernel where the
// composition has one); everything booked is still booked contact by contact.
//
// Threads: the contacts are evaluated block by block (each writes only its own
// contact, its own next history entry and its block's partial sums), then each
// body gathers its contacts' loads in contact order. Every sum is therefore
// taken in an order fixed by the state alone: the same bytes for any thread count
// (docs/numerics.md, Threads). One thread adds each contact's loads to its bodies
// as it goes, in that same order, which is the same bytes without the gather.
#include <algorithm>
#include <utility>

#include "core/parallel.hpp"
#include "dynamics/stages.hpp"

namespace millsim {
namespace {


// Contact ci's shared kinematics record, the history it continues and its pair's parameters.
void prepare(const MillModel& m, MillState& s, Workspace& ws, std::size_t ci, bool rolling_terms, ContactKinematics& k,
             ContactHistory& h, const PairParams*& p) {
  const Contact& c = s.contacts[ci];
  const Workspace::BodyKin& A = ws.kin[c.a];
  const Vec3 w_mill = Vec3(0, 0, s.mill_omega);
  k.n = c.normal;
  k.delta = c.delta;
  k.dt = m.dt;
  k.ra = c.point - A.x;
  const Vec3 va = A.v + A.w.cross(k.ra);
  Vec3 vb, wb;
  int mat_b;
  if (c.b >= 0) {
    const Workspace::BodyKin& B = ws.kin[c.b];
    k.rb = c.point - B.x;
    vb = B.v + B.w.cross(k.rb);
    wb = B.w;
    k.m_eff = A.hot.mass * B.hot.mass / (A.hot.mass + B.hot.mass);
    if (rolling_terms) {
      k.r_eff = A.hot.radius * B.hot.radius / (A.hot.radius + B.hot.radius);
      k.i_eff = 1.0 / (1.0 / A.hot.rolling_inertia + 1.0 / B.hot.rolling_inertia);
    }
    mat_b = B.hot.material;
  } else {
    // The liner's true surface velocity omega x r at the contact point.
    k.rb = c.point;
    vb = w_mill.cross(c.point);
    wb = w_mill;
    k.m_eff = A.hot.mass;
    k.r_eff = A.hot.radius;
    k.i_eff = A.hot.rolling_inertia;
    mat_b = m.parts[-1 - c.b].material;
  }
  k.v_rel = va - vb;
  k.vn = k.v_rel.dot(k.n);
  k.vt = k.v_rel - k.vn * k.n;
  k.w_rel = A.w - wb;
  k.w_b = wb;
  k.wall = c.b < 0;
  p = &m.pair(A.hot.material, mat_b);

  // A body pair has one entry at most, under a; distinct contacts take distinct entries.
  const int e = c.b >= 0 ? take_pair_history(s.history[c.a], c.b) : ws.match[ci];
  h = e >= 0 ? s.history[c.a][e].h : ContactHistory{};
}

// What the law made of contact ci: its next history entry, its loads on the two
// bodies (and the mill's parts), and its share of the step's books.
void finish(const MillModel& m, const MillState& s, Workspace& ws, std::size_t ci, const ContactKinematics& k,
            const ContactHistory& h, const ContactForces& f, Workspace::BlockSums& sum, Workspace::ContactLoad& load) {
  const Contact& c = s.contacts[ci];
  const Vec3& wa = ws.kin[c.a].w;
  const Vec3& wb = k.w_b;
  ws.next_history.entries[ws.slot[ci]] = HistoryEntry{c.b, false, c.normal, h, f.e_t, f.e_r};

  const Vec3 fn = f.fn * k.n;
  load.force = fn + f.ft;
  load.moment_a = k.ra.cross(fn) + f.ma_t + f.m_roll;
  // The tangential law dissipates at the full slip velocity, whose spin part is
  // R x f_t . w; a torque model that puts other moments on the bodies withholds
  // (or adds) the difference. What heats the bodies is what they actually lose.
  const double d_torque = (k.ra.cross(f.ft) - f.ma_t).dot(wa) + (-k.rb.cross(f.ft) - f.mb_t).dot(wb);
  load.heat = f.heat(m.dt) + d_torque;
  const Vec3 mn_b = -k.rb.cross(fn);
  load.moment_b = mn_b + f.mb_t - f.m_roll;
  if (c.b < 0) {
    sum.mill_moment += load.moment_b;
    Workspace::PartLoad& part = sum.parts[-1 - c.b];
    part.force -= load.force;
    part.moment += load.moment_b;
  }
  sum.e_n += f.e_n;
  sum.e_t += f.e_t;
  sum.e_r += f.e_r;
  Workspace::StepBooks& b = sum.books;
  b.spring_power += f.p_n + f.p_t + f.p_r;
  b.d_n += f.d_n;
  b.d_t += f.d_t;
  b.d_r += f.d_r;
  b.lost_t += f.lost_t;
  b.lost_r += f.lost_r;
  b.d_torque += d_torque;
}

// Contacts [c0, c1) a batch of the law's width at a time: their kinematics and
// histories, the law on the batch (ContactLaw::evaluate_batch), then each contact's
// entry, books and loads in contact order, each load handed to sink(ci, load).
template <class Sink>
void evaluate_range(const MillModel& m, MillState& s, Workspace& ws, std::size_t c0, std::size_t c1,
                    Workspace::BlockSums& sum, Sink&& sink) {
  constexpr int W = ContactLaw::kBatch;
  ContactKinematics k[W];
  ContactHistory h[W];
  ContactForces f[W];
  const PairParams* p[W];
  const bool rolling_terms = m.law->reads_rolling_terms();
  for (std::size_t b0 = c0; b0 < c1; b0 += W) {
    const int n = static_cast<int>(std::min<std::size_t>(W, c1 - b0));
    for (int l = 0; l < n; ++l) prepare(m, s, ws, b0 + l, rolling_terms, k[l], h[l], p[l]);
    m.law->evaluate_batch(n, p, k, h, f);
    for (int l = 0; l < n; ++l) {
      Workspace::ContactLoad load;
      finish(m, s, ws, b0 + l, k[l], h[l], f[l], sum, load);
      sink(b0 + l, load);
    }
  }
}

void add(Workspace::BlockSums& to, const Workspace::BlockSums& x) {
  to.e_n += x.e_n;
  to.e_t += x.e_t;
  to.e_r += x.e_r;
  to.mill_moment += x.mill_moment;
  for (std::size_t p = 0; p < to.parts.size(); ++p) {
    to.parts[p].force += x.parts[p].force;
    to.parts[p].moment += x.parts[p].moment;
  }
  Workspace::StepBooks& b = to.books;
  b.spring_power += x.books.spring_power;
  b.d_n += x.books.d_n;
  b.d_t += x.books.d_t;
  b.d_r += x.books.d_r;
  b.lost_t += x.books.lost_t;
  b.lost_r += x.books.lost_r;
  b.d_torque += x.books.d_torque;
}

// Each body's contacts in contact order, a's and b's alike (counting sort; only where
// the loads are gathered), and each contact's slot in the next history table, grouped
// by a in contact order.
void index_contacts_by_body(const MillState& s, Workspace& ws, bool gathered) {
  const std::size_t n = ws.hot.size();
  HistoryTable& next = ws.next_history;
  next.start.assign(n + 1, 0);
  for (const Contact& c : s.contacts) ++next.start[c.a + 1];
  for (std::size_t i = 0; i < n; ++i) next.start[i + 1] += next.start[i];
  next.entries.resize(s.contacts.size());
  ws.slot.resize(s.contacts.size());
  ws.slot_fill.assign(next.start.begin(), next.start.end() - 1);
  if (!gathered) {
    for (std::size_t ci = 0; ci < s.contacts.size(); ++ci) ws.slot[ci] = ws.slot_fill[s.contacts[ci].a]++;
    return;
  }
  ws.by_body_start.assign(n + 1, 0);
  for (const Contact& c : s.contacts) {
    ++ws.by_body_start[c.a + 1];
    if (c.b >= 0) ++ws.by_body_start[c.b + 1];
  }
  for (std::size_t i = 0; i < n; ++i) ws.by_body_start[i + 1] += ws.by_body_start[i];
  ws.by_body.resize(ws.by_body_start[n]);
  ws.by_body_fill.assign(ws.by_body_start.begin(), ws.by_body_start.end() - 1);
  for (std::size_t ci = 0; ci < s.contacts.size(); ++ci) {
    const Contact& c = s.contacts[ci];
    ws.by_body[ws.by_body_fill[c.a]++] = static_cast<int>(ci);
    ws.slot[ci] = ws.slot_fill[c.a]++;
    if (c.b >= 0) ws.by_body[ws.by_body_fill[c.b]++] = -1 - static_cast<int>(ci);  // negative: as b
  }
}

// Body i's loads from this step's contacts, in contact order.
void gather_loads(Workspace& ws, std::size_t i) {
  Vec3 f = Vec3::Zero(), mo = Vec3::Zero();
  double heat = 0;
  for (int j = ws.by_body_start[i]; j < ws.by_body_start[i + 1]; ++j) {
    const int ref = ws.by_body[j];
    const Workspace::ContactLoad& l = ws.load[ref >= 0 ? ref : -1 - ref];
    if (ref >= 0) {
      f += l.force;
      mo += l.moment_a;
    } else {
      f -= l.force;
      mo += l.moment_b;
    }
    heat += l.heat;
  }
  ws.force[i] = f;
  ws.moment[i] = mo;
  ws.power[i] = heat;
}

}  // namespace

void compute_contact_forces(const MillModel& m, MillState& s, Workspace& ws) {
  const std::size_t n = m.bodies.size(), nc = s.contacts.size();
  for_blocks(n, kBodiesPerBlock, m.threads, [&](std::size_t, std::size_t i0, std::size_t i1) {
    for (std::size_t i = i0; i < i1; ++i) ws.kin[i] = Workspace::BodyKin{s.x[i], s.v[i], s.w[i], ws.hot[i]};
  });
  match_history(m, s, ws);
  // On one thread each contact's loads go onto its two bodies as it is evaluated: in
  // contact order, which is the order the gather below adds them in, so the sums are
  // the same bytes; it saves the sort of the contacts by body and reading the loads back.
  const bool gathered = m.threads > 1;
  index_contacts_by_body(s, ws, gathered);
  const std::size_t blocks = block_count(nc, kContactsPerBlock);
  const std::size_t body_blocks = block_count(n, kBodiesPerBlock);
  Workspace::BlockSums zero;
  zero.parts.assign(m.parts.size(), Workspace::PartLoad{});
  ws.block_sums.resize(blocks, zero);
  for (auto& b : ws.block_sums) {
    b.e_n = b.e_t = b.e_r = 0;
    b.mill_moment.setZero();
    std::fill(b.parts.begin(), b.parts.end(), Workspace::PartLoad{});
    b.books = Workspace::StepBooks{};
  }
  // One thread keeps a contact's loads only when asked (Workspace::keep_loads): they go
  // straight onto the bodies, and storing them would be 80 bytes a contact written for nothing.
  if (gathered || ws.keep_loads) ws.load.resize(nc);
  if (gathered) {
    // A block of contacts runs on the thread that moved the first one's body a.
    const auto body_block = [&](std::size_t k) {
      return static_cast<std::size_t>(s.contacts[k * kContactsPerBlock].a) / kBodiesPerBlock;
    };
    for_blocks_by_body(nc, kContactsPerBlock, m.threads, body_blocks, body_block,
                       [&](std::size_t k, std::size_t c0, std::size_t c1) {
                         evaluate_range(m, s, ws, c0, c1, ws.block_sums[k],
                                        [&](std::size_t ci, const Workspace::ContactLoad& l) { ws.load[ci] = l; });
                       });
  } else {
    std::fill(ws.force.begin(), ws.force.end(), Vec3::Zero());
    std::fill(ws.moment.begin(), ws.moment.end(), Vec3::Zero());
    std::fill(ws.power.begin(), ws.power.end(), 0.0);
    for_blocks(nc, kContactsPerBlock, 1, [&](std::size_t k, std::size_t c0, std::size_t c1) {
      evaluate_range(m, s, ws, c0, c1, ws.block_sums[k], [&](std::size_t ci, const Workspace::ContactLoad& l) {
        if (ws.keep_loads) ws.load[ci] = l;
        const Contact& c = s.contacts[ci];
        ws.force[c.a] += l.force;
        ws.moment[c.a] += l.moment_a;
        ws.power[c.a] += l.heat;
        if (c.b >= 0) {
          ws.force[c.b] -= l.force;
          ws.moment[c.b] += l.moment_b;
          ws.power[c.b] += l.heat;
        }
      });
    });
  }
  Workspace::BlockSums total = zero;
  for (const auto& b : ws.block_sums) add(total, b);

  // Each body sums its loads in contact order (unless they went onto it above); a
  // spring of its last step that no contact continued lets go of its energy, heating
  // this body here and its partner after the pass.
  ws.released.resize(body_blocks);
  for (auto& r : ws.released) {
    r.lost_t = r.lost_r = 0;
    r.partner.clear();
  }
  for_blocks(n, kBodiesPerBlock, m.threads, [&](std::size_t k, std::size_t i0, std::size_t i1) {
    Workspace::Released& rel = ws.released[k];
    for (std::size_t i = i0; i < i1; ++i) {
      if (gathered) gather_loads(ws, i);
      for (const HistoryEntry& e : s.history[i]) {
        if (e.taken) continue;
        rel.lost_t += e.e_t;
        rel.lost_r += e.e_r;
        const double h = (e.e_t + e.e_r) / m.dt;
        ws.power[i] += h;
        if (e.b >= 0) rel.partner.push_back({e.b, h});
      }
    }
  });
  for (const auto& rel : ws.released) {
    total.books.lost_t += rel.lost_t;
    total.books.lost_r += rel.lost_r;
    for (const auto& [b, h] : rel.partner) ws.power[b] += h;
  }
  std::swap(s.history, ws.next_history);

  ws.e_n = total.e_n;
  ws.e_t = total.e_t;
  ws.e_r = total.e_r;
  ws.books = total.books;
  ws.parts = total.parts;
  // The motor holds the speed law against the charge: its torque cancels the contact moments.
  s.mill_torque = -total.mill_moment.z();
}

}  // namespace millsim
