#pragma once
// MillState: everything that changes during a run. A checkpoint is this struct.
#include <cstdint>
#include <span>
#include <vector>

#include "contact/kinematics.hpp"
#include "core/types.hpp"

namespace millsim {

// One contact as resolved this step (one per touching pair, or per face of a mesh part).
struct Contact {
  int a = 0;            // body index
  int b = 0;            // body index (> a), or -1 - part index for a mill mesh part
  Vec3 point = Vec3::Zero();   // m, world
  Vec3 normal = Vec3::Zero();  // unit, from b to a
  double delta = 0;            // m, overlap
  // What the law makes of it lives in the force stage's scratch (Workspace::load): a
  // contact is written by detection and read by every later stage, so it stays 64 bytes.
};

// Memory of one contact, kept with body a between steps; its partner is its slot's
// (HistoryTable::partner), the one copy matching scans. One cache line: the table is
// read and written once a step, and past the cache every line costs a trip to memory.
struct alignas(64) HistoryEntry {
  ContactHistory h;
  double e_t = 0, e_r = 0;  // J its springs hold: released to the books if no contact takes it
};
static_assert(sizeof(HistoryEntry) == 64);

// The contacts' memory grouped by body a, as one compressed table of slots: body i's
// are slots start[i] .. start[i+1]), each naming its partner and its entry. The force
// stage writes the entries in contact order, as it evaluates them (a sequential
// stream), and only the slots' two small indices in body order.
struct HistoryTable {
  std::vector<int> start;    // bodies + 1 offsets into the slots
  std::vector<int> partner;  // per slot: its contact's b, which matching scans
  std::vector<int> at;       // per slot: its entry
  std::vector<HistoryEntry> entries;
  // Per entry: its contact's normal, written for mesh contacts only, which match across
  // triangles by it (a body pair's partner says which it is). Kept apart, so the many
  // pair contacts read and write no normal.
  std::vector<Vec3> normals;
  // Per slot: set while the next step matches its contacts, one entry to one contact.
  // Kept apart, so that matching leaves the entries' lines clean (nothing to write back
  // of a table that is read once) and the pass over the springs no contact took reads
  // a byte a slot.
  std::vector<char> taken;
  void reset(std::size_t bodies) {
    start.assign(bodies + 1, 0);
    partner.clear();
    at.clear();
    entries.clear();
    normals.clear();
    taken.clear();
  }
  // The force stage's writing of the next table: nc contacts' entries, slots and flags;
  // slot e names contact ci (of partner b).
  void resize_slots(std::size_t nc) {
    entries.resize(nc);
    normals.resize(nc);
    partner.resize(nc);
    at.resize(nc);
    taken.assign(nc, 0);
  }
  void set_slot(int e, int ci, int b) {
    partner[static_cast<std::size_t>(e)] = b;
    at[static_cast<std::size_t>(e)] = ci;
  }
  HistoryEntry& entry(std::size_t slot) { return entries[static_cast<std::size_t>(at[slot])]; }
  const HistoryEntry& entry(std::size_t slot) const { return entries[static_cast<std::size_t>(at[slot])]; }
  // A mesh contact's slot only: its last normal.
  const Vec3& normal(std::size_t slot) const { return normals[static_cast<std::size_t>(at[slot])]; }
  // Body i's entries, in slot order (for tests and tools).
  std::vector<HistoryEntry> of(std::size_t i) const {
    std::vector<HistoryEntry> out;
    for (int e = start[i]; e < start[i + 1]; ++e) out.push_back(entry(static_cast<std::size_t>(e)));
    return out;
  }
};

// Running energy books (J), all since the drive started (t = 0). Each book is
// summed from the sub-models' own dissipation at every contact (docs/equations.md,
// Energy books), never from the balance, so the balance is a check:
//   work_in = dE_kin + dE_pot + d(elastic) + diss_n + diss_t + diss_r + diss_torque + integrator.
struct EnergyLedger {
  double work_in = 0;                        // drive work, integral of torque * omega
  double diss_n = 0, diss_t = 0, diss_r = 0; // dissipated by the normal, tangential, rolling mechanisms
  double diss_torque = 0;  // work the torque model withholds from the bodies' spin (0 for "standard"; signed)
  double elastic_n = 0, elastic_t = 0, elastic_r = 0;  // held in contact springs now
  double kinetic0 = 0, potential0 = 0, elastic0 = 0;   // at t = 0, for the balance
  // The integrator line's parts: the springs' work at the laws' own rates, the spring
  // energy released to the books (projection, ended contacts), and the step's own
  // second-order kinetic term (the kick at t^n forces, the free-rotation splitting).
  double spring_work = 0, released = 0, kick = 0;
  double dissipated() const { return diss_n + diss_t + diss_r; }
  double elastic() const { return elastic_n + elastic_t + elastic_r; }
  // The symplectic step's energy error, J (signed, bounded: docs/equations.md).
  double integrator() const { return spring_work - (elastic() - elastic0) - released - kick; }
  void open() { work_in = diss_n = diss_t = diss_r = diss_torque = spring_work = released = kick = 0; }
};

struct MillState {
  double time = 0;       // s, negative while settling; 0 when the drive starts
  std::int64_t step = 0;
  std::vector<Vec3> x;   // m, centre of mass, world
  std::vector<Vec3> v;   // m/s, world
  std::vector<Quat> q;   // principal frame -> world
  std::vector<Vec3> w;   // rad/s, world
  double mill_angle = 0; // rad
  double mill_omega = 0; // rad/s
  double mill_torque = 0;  // N m, drive torque about +z this step (= -sum of contact moments)

  std::vector<Contact> contacts;             // this step's, in a deterministic order
  HistoryTable history;                       // per body a
  EnergyLedger energy;
};

}  // namespace millsim
