#pragma once
#include "dynamics/workspace.hpp"

namespace millsim {

// Advances the state by one time step m.dt.
void step(const MillModel& m, MillState& s, Workspace& ws);

}  // namespace millsim
