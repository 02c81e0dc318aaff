// Stage 4: the energy books. Each sub-model's dissipation over the step is the
// work its forces and moments actually did on both bodies (and the mill),
// taken negative, less the change of the energy its springs hold:
//   D_k = -sum_bodies (F_k . v_mid + M_k . w_mid) dt - (E_k^new - E_k^old).
// This holds for a scaled torque too, whose moments do not pair with its force.
// The drive's work is the motor torque times the mill speed.
#include "dynamics/stages.hpp"

namespace millsim {

void account_energy(const MillModel& m, MillState& s, Workspace& ws) {
  double w_n = 0, w_t = 0, w_r = 0;
  for (int i = 0; i < m.body_count(); ++i) {
    w_n += ws.f_n[i].dot(ws.v_mid[i]) + ws.m_n[i].dot(ws.w_mid[i]);
    w_t += ws.f_t[i].dot(ws.v_mid[i]) + ws.m_t[i].dot(ws.w_mid[i]);
    w_r += ws.m_r[i].dot(ws.w_mid[i]);
  }
  const double wm = ws.mill_omega_mid;
  w_n += ws.mill_m_n.z() * wm;
  w_t += ws.mill_m_t.z() * wm;
  w_r += ws.mill_m_r.z() * wm;

  EnergyLedger& e = s.energy;
  e.diss_n += -w_n * m.dt - (ws.e_n - e.elastic_n);
  e.diss_t += -w_t * m.dt - (ws.e_t - e.elastic_t);
  e.diss_r += -w_r * m.dt - (ws.e_r - e.elastic_r);
  e.elastic_n = ws.e_n;
  e.elastic_t = ws.e_t;
  e.elastic_r = ws.e_r;
  e.work_in += s.mill_torque * wm * m.dt;
}

}  // namespace millsim
