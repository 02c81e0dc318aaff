#pragma once
// The whole charge's energy per kg, for comparing configurations (docs/2d-vs-3d.md):
// every charge body at every per-body sample in the window is one draw of "an element of
// the charge" (thesis section 5.2, which reads it off one instrumented ball), so a 37-disk
// 2D charge and a 1,476-ball 3D charge give distributions in the same units.
#include <nlohmann/json.hpp>

#include "measure/charge_series.hpp"

namespace millsim::measure {

struct EnergyPerKg {
  double mean = 0, sd = 0;  // J/kg
  double entropy = 0;       // nats, differential entropy of the J/kg values (stats::differential_entropy)
  double entropy_bin = 0;   // J/kg, the histogram's bin width
};

struct ChargeEnergy {
  // e_p = -g_y (y + R) (from the lowest shell point), e_k = |v|^2 / 2, e_r = w.I_world w / (2 m),
  // e = e_p + e_k (the thesis's "sum of the potential and kinetic energy"), e_all = e + e_r.
  EnergyPerKg e_p, e_k, e_r, e, e_all;
  double power_W_per_kg = 0;  // drive power over the window / mass of all bodies (NaN without /mill/torque)
  int bodies = 0;             // charge bodies (instrumented ones left out)
  int samples = 0;            // per-body samples in the window
};

// Over the per-body samples with from <= t <= to. Throws InputError naming the run when the
// window holds fewer than 2 samples or the run lacks masses or attitudes.
ChargeEnergy charge_energy(const ChargeSeries& c, double from, double to);

nlohmann::json to_json(const ChargeEnergy& e);

}  // namespace millsim::measure
