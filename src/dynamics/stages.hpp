#pragma once
// The stages of one step, each in its own file, called in order by step().
#include "dynamics/workspace.hpp"

namespace millsim {

void detect_contacts(const MillModel& m, MillState& s, Workspace& ws);        // contact_detection.cpp
void compute_contact_forces(const MillModel& m, MillState& s, Workspace& ws); // contact_forces.cpp
void match_history(const MillModel& m, MillState& s, Workspace& ws);          // history_match.cpp (called by the force stage)
double history_window_cos(const MillModel& m);                                // history_match.cpp
void hand_forces_to_bullet(const MillModel& m, const MillState& s, Workspace& ws);  // integrator.cpp
// The integrator's kick term of bodies [i0, i1) once their loads are final (the force
// stage calls it block by block); hand_forces_to_bullet books the blocks' sum.
double kick_of_bodies(const MillModel& m, const MillState& s, Workspace& ws, std::size_t i0, std::size_t i1);  // integrator.cpp
void book_free_rotation(const MillModel& m, const MillState& s, Workspace& ws);     // integrator.cpp
void account_energy(const MillModel& m, MillState& s, Workspace& ws);         // energy_books.cpp

// Body pairs are matched where their forces are computed: the slot of a's last step
// with partner b, taken, or -1 if there is none or it is taken. A body pair has one
// contact, so one slot at most. Here, inline: it runs for every pair contact of every step.
inline int take_pair_history(HistoryTable& t, int a, int b) {
  const int e0 = t.start[a], e1 = t.start[a + 1];
  for (int e = e0; e < e1; ++e) {
    if (t.partner[e] != b) continue;
    if (t.taken[e]) return -1;
    t.taken[e] = 1;
    return e;
  }
  return -1;
}

}  // namespace millsim
