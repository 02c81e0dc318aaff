#pragma once
// Energies of the state (J), for the books and the output.
#include "model/model.hpp"
#include "model/state.hpp"

namespace millsim {

double kinetic_translational(const MillModel& m, const MillState& s);
double kinetic_rotational(const MillModel& m, const MillState& s);
double potential(const MillModel& m, const MillState& s);  // -m g.(x - pe_origin)

// work_in - (change of kinetic + potential + elastic since t = 0 + every book +
// the integrator line), J: the two sides are summed independently, so a law whose
// forces do not match its own account shows here.
double balance_error(const MillModel& m, const MillState& s);

}  // namespace millsim
