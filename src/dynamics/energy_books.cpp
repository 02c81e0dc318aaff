// Stage 4: the energy books. Every line is summed from what the sub-models
// report at each contact (their own dissipation, their springs' work) and from
// the integrator's closed-form kick term; none is what the balance leaves over.
// The drive's work is the motor torque times the mill speed the contacts saw.
#include "dynamics/stages.hpp"

namespace millsim {

void account_energy(const MillModel& m, MillState& s, Workspace& ws) {
  const Workspace::StepBooks& b = ws.books;
  EnergyLedger& e = s.energy;
  const double dt = m.dt;
  e.diss_n += b.d_n * dt;
  e.diss_t += b.d_t * dt + b.lost_t;
  e.diss_r += b.d_r * dt + b.lost_r;
  e.diss_torque += b.d_torque * dt;
  e.spring_work += b.spring_power * dt;
  e.released += b.lost_t + b.lost_r;
  e.kick += b.kick;
  e.elastic_n = ws.e_n;
  e.elastic_t = ws.e_t;
  e.elastic_r = ws.e_r;
  e.work_in += s.mill_torque * s.mill_omega * dt;
}

}  // namespace millsim
