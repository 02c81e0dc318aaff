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
#include <cstring>
#include <utility>

#include "core/parallel.hpp"
#include "dynamics/stages.hpp"

namespace millsim {
namespace {


// Contact c's lever arms, relative velocity, partner spin and effective mass (the
// shared part of the kinematics, for either path below). This helper and the three
// after it are forced inline: left out of line, their values went through memory and
// the fused law's path was 3.5 % slower (docs/performance.md).
struct Motion {
  Vec3 ra, rb, v_rel, w_b;
  double m_eff;
  const Workspace::BodyKin* b;  // null against a mill part
  int mat_b;
};
[[gnu::always_inline]] inline Motion motion(const MillModel& m, const MillState& s, const Workspace& ws, const Contact& c) {
  const Workspace::BodyKin& A = ws.kin[c.a];
  const Vec3 w_mill = Vec3(0, 0, s.mill_omega);
  Motion o;
  o.ra = c.point - A.x;
  const Vec3 va = A.v + A.w.cross(o.ra);
  Vec3 vb;
  if (c.b >= 0) {
    const Workspace::BodyKin& B = ws.kin[c.b];
    o.rb = c.point - B.x;
    vb = B.v + B.w.cross(o.rb);
    o.w_b = B.w;
    o.m_eff = A.hot.mass * B.hot.mass / (A.hot.mass + B.hot.mass);
    o.b = &B;
    o.mat_b = B.hot.material;
  } else {
    // The liner's true surface velocity omega x r at the contact point.
    o.rb = c.point;
    vb = w_mill.cross(c.point);
    o.w_b = w_mill;
    o.m_eff = A.hot.mass;
    o.b = nullptr;
    o.mat_b = m.parts[-1 - c.b].material;
  }
  o.v_rel = va - vb;
  return o;
}

// The history contact ci continues, or null. A body pair has one slot at most, under a;
// distinct contacts take distinct slots.
[[gnu::always_inline]] inline const ContactHistory* carried(MillState& s, const Workspace& ws, std::size_t ci) {
  const Contact& c = s.contacts[ci];
  const int e = c.b >= 0 ? take_pair_history(s.history, c.a, c.b) : ws.match[ci];
  return e >= 0 ? &s.history.entry(static_cast<std::size_t>(e)).h : nullptr;
}

// Contact ci's shared kinematics record, the history it continues and its pair's parameters.
// (A fused kernel takes its lanes instead, prepare_lane below, which needs no r_eff or i_eff.)
void prepare(const MillModel& m, MillState& s, Workspace& ws, std::size_t ci, ContactKinematics& k, ContactHistory& h,
             const PairParams*& p) {
  const Contact& c = s.contacts[ci];
  const Workspace::BodyKin& A = ws.kin[c.a];
  const Motion o = motion(m, s, ws, c);
  k.n = c.normal;
  k.delta = c.delta;
  k.dt = m.dt;
  k.ra = o.ra;
  k.rb = o.rb;
  k.m_eff = o.m_eff;
  if (o.b) {
    k.r_eff = A.hot.radius * o.b->hot.radius / (A.hot.radius + o.b->hot.radius);
    k.i_eff = 1.0 / (1.0 / A.hot.rolling_inertia + 1.0 / o.b->hot.rolling_inertia);
  } else {
    k.r_eff = A.hot.radius;
    k.i_eff = A.hot.rolling_inertia;
  }
  k.v_rel = o.v_rel;
  k.vn = k.v_rel.dot(k.n);
  k.vt = k.v_rel - k.vn * k.n;
  k.w_rel = A.w - o.w_b;
  k.w_b = o.w_b;
  k.wall = c.b < 0;
  p = &m.pair(A.hot.material, o.mat_b);
  const ContactHistory* e = carried(s, ws, ci);
  h = e ? *e : ContactHistory{};
}

// The same for a fused kernel: straight into lane l of its batch (the values prepare
// would put in the record, and no more); w_b for finish.
[[gnu::always_inline]] inline void prepare_lane(const MillModel& m, MillState& s, Workspace& ws, std::size_t ci,
                                                FusedIn& in, int l, Vec3& w_b) {
  const Contact& c = s.contacts[ci];
  const Motion o = motion(m, s, ws, c);
  const Vec3& n = c.normal;
  const double vn = o.v_rel.dot(n);
  const Vec3 vt = o.v_rel - vn * n;
  in.nx[l] = n.x(), in.ny[l] = n.y(), in.nz[l] = n.z();
  in.delta[l] = c.delta, in.vn[l] = vn, in.dt[l] = m.dt;
  in.vtx[l] = vt.x(), in.vty[l] = vt.y(), in.vtz[l] = vt.z();
  in.rax[l] = o.ra.x(), in.ray[l] = o.ra.y(), in.raz[l] = o.ra.z();
  in.rbx[l] = o.rb.x(), in.rby[l] = o.rb.y(), in.rbz[l] = o.rb.z();
  in.m_eff[l] = o.m_eff;
  in.p[l] = &m.pair(ws.kin[c.a].hot.material, o.mat_b);
  const ContactHistory* e = carried(s, ws, ci);
  const ContactHistory h = e ? *e : ContactHistory{};
  in.xix[l] = h.xi.x(), in.xiy[l] = h.xi.y(), in.xiz[l] = h.xi.z();
  in.mrx[l] = h.mr.x(), in.mry[l] = h.mr.y(), in.mrz[l] = h.mr.z();
  w_b = o.w_b;
}

// What the law made of contact ci (lever arms ra, rb; the partner's spin wb): its next
// history entry, its loads on the two bodies (and the mill's parts), and its share of
// the step's books.
[[gnu::always_inline]] inline void finish(const MillModel& m, const MillState& s, Workspace& ws, std::size_t ci,
                                          const Vec3& ra, const Vec3& rb, const Vec3& wb, const ContactHistory& h,
                                          const ContactForces& f, Workspace::BlockSums& sum,
                                          Workspace::ContactLoad& load) {
  const Contact& c = s.contacts[ci];
  const Vec3& n = c.normal;
  const Vec3& wa = ws.kin[c.a].w;
  ws.next_history.entries[ci] = HistoryEntry{h, f.e_t, f.e_r};

  const Vec3 fn = f.fn * n;
  load.force = fn + f.ft;
  load.moment_a = ra.cross(fn) + f.ma_t + f.m_roll;
  // The tangential law dissipates at the full slip velocity, whose spin part is
  // R x f_t . w; a torque model that puts other moments on the bodies withholds
  // (or adds) the difference. What heats the bodies is what they actually lose.
  const double d_torque = (ra.cross(f.ft) - f.ma_t).dot(wa) + (-rb.cross(f.ft) - f.mb_t).dot(wb);
  load.heat = f.heat(m.dt) + d_torque;
  const Vec3 mn_b = -rb.cross(fn);
  load.moment_b = mn_b + f.mb_t - f.m_roll;
  if (c.b < 0) {  // a mesh contact: its normal kept for matching, its loads on the mill
    ws.next_history.normals[ci] = c.normal;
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
// histories, the law on the batch, then each contact's entry, books and loads in
// contact order, each load handed to sink(ci, load). A fused kernel's batch goes
// from the contacts into its lanes and from its lanes to the books, with no
// per-contact record between; any other law takes the records (ContactLaw::evaluate_batch).
template <class Sink>
void evaluate_range(const MillModel& m, MillState& s, Workspace& ws, std::size_t c0, std::size_t c1,
                    Workspace::BlockSums& sum, Sink&& sink) {
  constexpr int W = ContactLaw::kBatch;
  if (const FusedLaw* law = m.law->fused()) {
    FusedIn in;
    FusedOut o;
    Vec3 wb[W];
    for (std::size_t b0 = c0; b0 < c1; b0 += W) {
      const int n = static_cast<int>(std::min<std::size_t>(W, c1 - b0));
      for (int l = 0; l < n; ++l) prepare_lane(m, s, ws, b0 + l, in, l, wb[l]);
      law->apply_lanes(n, in, o);
      for (int l = 0; l < n; ++l) {
        ContactForces f;
        ContactHistory h;
        lane_record(o, l, f, h);
        Workspace::ContactLoad load;
        finish(m, s, ws, b0 + l, Vec3(in.rax[l], in.ray[l], in.raz[l]), Vec3(in.rbx[l], in.rby[l], in.rbz[l]), wb[l], h,
               f, sum, load);
        sink(b0 + l, load);
      }
    }
    return;
  }
  ContactKinematics k[W];
  ContactHistory h[W];
  ContactForces f[W];
  const PairParams* p[W];
  for (std::size_t b0 = c0; b0 < c1; b0 += W) {
    const int n = static_cast<int>(std::min<std::size_t>(W, c1 - b0));
    for (int l = 0; l < n; ++l) prepare(m, s, ws, b0 + l, k[l], h[l], p[l]);
    m.law->evaluate_batch(n, p, k, h, f);
    for (int l = 0; l < n; ++l) {
      Workspace::ContactLoad load;
      finish(m, s, ws, b0 + l, k[l].ra, k[l].rb, k[l].w_b, h[l], f[l], sum, load);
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

// The slots of the next history table: grouped by a, each body's in contact order (a
// counting sort; one thread needs no more). Contact ci's entry will be entries[ci].
void index_contacts(const MillState& s, Workspace& ws) {
  const std::size_t n = ws.hot.size(), nc = s.contacts.size();
  HistoryTable& next = ws.next_history;
  next.start.assign(n + 1, 0);
  for (const Contact& c : s.contacts) ++next.start[c.a + 1];
  for (std::size_t i = 0; i < n; ++i) next.start[i + 1] += next.start[i];
  next.resize_slots(nc);
  ws.slot_fill.assign(next.start.begin(), next.start.end() - 1);
  for (std::size_t ci = 0; ci < nc; ++ci) {
    const Contact& c = s.contacts[ci];
    next.set_slot(ws.slot_fill[c.a]++, static_cast<int>(ci), c.b);
  }
}

// The same slots on threads, and each body's contacts in contact order, a's and b's
// alike, for the gather. Each thread counts a contiguous share of the contacts per
// body; a body's slots then go share by share, each share's in contact order: the
// order of the counting sort above, for any number of threads.
void index_contacts_by_body(const MillState& s, Workspace& ws, int threads) {
  const std::size_t n = ws.hot.size(), nc = s.contacts.size();
  HistoryTable& next = ws.next_history;
  next.start.resize(n + 1);
  next.resize_slots(nc);
  ws.by_body_start.resize(n + 1);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp single
    ws.index_counts.resize(2 * static_cast<std::size_t>(nt) * n);
    // Thread t's counts: by a (the slots), by a or b (the gather); then its offsets.
    int* const ca = ws.index_counts.data() + 2 * static_cast<std::size_t>(t) * n;
    int* const cb = ca + n;
    std::fill(ca, ca + 2 * n, 0);
    const std::size_t c0 = nc * t / nt, c1 = nc * (t + 1) / nt;
    for (std::size_t ci = c0; ci < c1; ++ci) {
      const Contact& c = s.contacts[ci];
      ++ca[c.a];
      ++cb[c.a];
      if (c.b >= 0) ++cb[c.b];
    }
#pragma omp barrier
#pragma omp single
    {
      int sa = 0, sb = 0;
      for (std::size_t i = 0; i < n; ++i) {
        next.start[i] = sa;
        ws.by_body_start[i] = sb;
        for (int u = 0; u < nt; ++u) {
          int* const ua = ws.index_counts.data() + 2 * static_cast<std::size_t>(u) * n;
          int* const ub = ua + n;
          const int xa = ua[i], xb = ub[i];
          ua[i] = sa, ub[i] = sb;
          sa += xa, sb += xb;
        }
      }
      next.start[n] = sa;
      ws.by_body_start[n] = sb;
      ws.by_body.resize(static_cast<std::size_t>(sb));
    }
    for (std::size_t ci = c0; ci < c1; ++ci) {
      const Contact& c = s.contacts[ci];
      next.set_slot(ca[c.a]++, static_cast<int>(ci), c.b);
      ws.by_body[cb[c.a]++] = static_cast<int>(ci);
      if (c.b >= 0) ws.by_body[cb[c.b]++] = -1 - static_cast<int>(ci);  // negative: as b
    }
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
  if (gathered)
    index_contacts_by_body(s, ws, m.threads);
  else
    index_contacts(s, ws);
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
    // Blocks go to threads by count (by the first contact's body a, the lower index of
    // its pair, the first thread got three quarters of the pair blocks).
    for_blocks(nc, kContactsPerBlock, m.threads, [&](std::size_t k, std::size_t c0, std::size_t c1) {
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
  ws.kick_sums.resize(body_blocks);
  for (auto& r : ws.released) {
    r.lost_t = r.lost_r = 0;
    r.partner.clear();
  }
  for_blocks(n, kBodiesPerBlock, m.threads, [&](std::size_t blk, std::size_t i0, std::size_t i1) {
    Workspace::Released& rel = ws.released[blk];
    if (gathered)
      for (std::size_t i = i0; i < i1; ++i) gather_loads(ws, i);
    ws.kick_sums[blk] = kick_of_bodies(m, s, ws, i0, i1);  // the block's loads are final
    // The block's entries no contact took, found by a scan of its flags (most are taken),
    // in entry order: body by body, each body's in its order, as a loop over them would.
    const int* start = s.history.start.data();
    const char* taken = s.history.taken.data();
    const char* const end = taken + start[i1];
    std::size_t i = i0;
    for (const char* t = taken + start[i0]; t < end; ++t) {
      t = static_cast<const char*>(std::memchr(t, 0, static_cast<std::size_t>(end - t)));
      if (!t) break;
      const int e_index = static_cast<int>(t - taken);
      while (start[i + 1] <= e_index) ++i;
      const HistoryEntry& e = s.history.entry(static_cast<std::size_t>(e_index));
      rel.lost_t += e.e_t;
      rel.lost_r += e.e_r;
      const double h = (e.e_t + e.e_r) / m.dt;
      ws.power[i] += h;
      const int b = s.history.partner[static_cast<std::size_t>(e_index)];
      if (b >= 0) rel.partner.push_back({b, h});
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
