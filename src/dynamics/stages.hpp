#pragma once
// The stages of one step, each in its own file, called in order by step().
#include "dynamics/workspace.hpp"

namespace millsim {

void detect_contacts(const MillModel& m, MillState& s, Workspace& ws);        // contact_detection.cpp
void compute_contact_forces(const MillModel& m, MillState& s, Workspace& ws); // contact_forces.cpp
void match_history(const MillModel& m, MillState& s, Workspace& ws);          // history_match.cpp (called by the force stage)
double history_window_cos(const MillModel& m);                                // history_match.cpp
int take_pair_history(HistoryTable& t, int a, int b);                     // history_match.cpp: a's entry index or -1
void hand_forces_to_bullet(const MillModel& m, const MillState& s, Workspace& ws);  // integrator.cpp
void book_free_rotation(const MillModel& m, const MillState& s, Workspace& ws);     // integrator.cpp
void account_energy(const MillModel& m, MillState& s, Workspace& ws);         // energy_books.cpp

}  // namespace millsim
