#pragma once
#include "model/model.hpp"
#include "model/state.hpp"

namespace millsim {

// Bodies at rest, placed without overlap in the lower part of the mill (lowest
// lattice sites first; jittered and randomly turned when placement is random),
// instrumented bodies first. Bodies in m.start take the file's positions (and
// velocities, spins, attitudes where given) exactly, after checks that they lie
// in the mill and clear of each other; the rest are placed around them.
// Throws InputError when the charge does not fit or a start file is refused.
MillState initial_state(const MillModel& m);

// A state with every body at rest at the given positions (tests, tools).
MillState state_at(const MillModel& m, const std::vector<Vec3>& positions);

}  // namespace millsim
