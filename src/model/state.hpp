#pragma once
// MillState: everything that changes during a run. A checkpoint is this struct.
#include <cstdint>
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
  ContactForces f;             // written by the force stage
};

// Memory of one contact, kept with body a between steps.
struct HistoryEntry {
  int b = 0;
  Vec3 normal = Vec3::Zero();  // last normal: matches mesh contacts across triangles
  ContactHistory h;
};

// Running energy books (J), all since the drive started (t = 0).
struct EnergyLedger {
  double work_in = 0;                        // drive work, integral of torque * omega
  double diss_n = 0, diss_t = 0, diss_r = 0; // dissipated by normal, tangential, rolling parts
  double elastic_n = 0, elastic_t = 0, elastic_r = 0;  // held in contact springs now
  double kinetic0 = 0, potential0 = 0, elastic0 = 0;   // at t = 0, for the balance
  double dissipated() const { return diss_n + diss_t + diss_r; }
  double elastic() const { return elastic_n + elastic_t + elastic_r; }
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
  std::vector<std::vector<HistoryEntry>> history;  // per body a
  EnergyLedger energy;
};

}  // namespace millsim
