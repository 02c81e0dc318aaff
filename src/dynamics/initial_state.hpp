#pragma once
#include "model/model.hpp"
#include "model/state.hpp"

namespace millsim {

// Bodies at rest, placed without overlap in the lower part of the mill (lowest
// lattice sites first; jittered and randomly turned when placement is random),
// instrumented bodies first. Throws InputError when the charge does not fit.
MillState initial_state(const MillModel& m);

// A state with every body at rest at the given positions (tests, tools).
MillState state_at(const MillModel& m, const std::vector<Vec3>& positions);

}  // namespace millsim
