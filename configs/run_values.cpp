#include "configs/run_values.hpp"

#include <cmath>
#include <limits>

namespace millsim::configs {

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> q = {
      {"E_mean", "/charge_energy/E/mean_J_per_kg", "J/kg", "mean energy E = E_p + E_k of a charge body, per kg (thesis mu_E)"},
      {"E_sd", "/charge_energy/E/sd_J_per_kg", "J/kg", "energy fluctuation: sd of E per kg (thesis sigma_E)"},
      {"E_entropy", "/charge_energy/E/entropy", "nats", "differential entropy of E per kg (thesis S/k, section 5.2)"},
      {"Ep_mean", "/charge_energy/E_p/mean_J_per_kg", "J/kg", "mean potential energy per kg"},
      {"Ek_mean", "/charge_energy/E_k/mean_J_per_kg", "J/kg", "mean translational kinetic energy per kg"},
      {"Er_mean", "/charge_energy/E_r/mean_J_per_kg", "J/kg", "mean rotational kinetic energy per kg"},
      {"Ek_sd", "/charge_energy/E_k/sd_J_per_kg", "J/kg", "sd of the translational kinetic energy per kg"},
      {"power_W_per_kg", "/charge_energy/power_W_per_kg", "W/kg", "drive power per kg of charge"},
      {"centrifuged", "/centrifuging/fraction", "", "fraction of the charge centrifuging (turn ratio >= 0.5)"},
      {"turn_ratio", "/centrifuging/mean_turn_ratio", "", "mean turn ratio of the charge bodies"},
      {"toe_deg", "/charge_motion/toe_deg", "deg", "toe angle from the bottom (negative: the falling side)"},
      {"shoulder_deg", "/charge_motion/shoulder_deg", "deg", "shoulder angle from the bottom"},
      {"coc_x", "/charge_motion/centre_of_circulation_m/0", "m", "centre of circulation, x"},
      {"coc_y", "/charge_motion/centre_of_circulation_m/1", "m", "centre of circulation, y"},
      {"body_Ep_mean", "/E_p/mean", "J/kg", "instrumented body: E_p mean per kg (camera track)"},
      {"body_Ek_mean", "/E_k/mean", "J/kg", "instrumented body: E_k mean per kg (camera track)"},
      {"body_Er_mean", "/E_r/mean", "J/kg", "instrumented body: E_r mean per kg (gyro)"},
      {"body_Ek_sd", "/E_k/sd", "J/kg", "instrumented body: E_k sd per kg"},
  };
  return q;
}

std::vector<RunValues> collect(const Config& c, const sweep::Catalogue& cat) {
  std::map<std::int64_t, double> speed_of;
  for (const sweep::PointRow& p : cat.points())
    if (!p.values.empty() && p.values[0].is_number()) speed_of[p.point] = p.values[0].get<double>();
  std::vector<RunValues> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const sweep::RunRow& r : cat.runs()) {
    if (r.status != "done" || !r.measure.is_object() || !speed_of.count(r.point)) continue;
    RunValues v;
    v.config = c.name;
    v.speed = speed_of[r.point];
    v.seed = r.seed;
    const nlohmann::json& m = r.measure;
    // The instrumented body's measurands are per body; per kg they compare across bodies.
    const double mass = m.contains("body_mass_kg") && m["body_mass_kg"].is_number() ? m["body_mass_kg"].get<double>() : nan;
    for (const Quantity& q : quantities()) {
      const nlohmann::json::json_pointer ptr(q.pointer);
      double x = nan;
      if (m.contains(ptr) && m[ptr].is_number()) x = m[ptr].get<double>();
      if (q.key.rfind("body_", 0) == 0) x /= mass;
      v.v[q.key] = x;
    }
    const nlohmann::json::json_pointer occ("/charge_motion/occupancy");
    if (m.contains(occ)) v.occupancy = m[occ];
    if (m.contains("configuration")) v.configuration = m["configuration"];
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace millsim::configs
