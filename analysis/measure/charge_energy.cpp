#include "measure/charge_energy.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "stats/entropy.hpp"

namespace millsim::measure {
namespace {

EnergyPerKg stats_of(const std::vector<double>& x) {
  EnergyPerKg s;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  try {
    const stats::DifferentialEntropy h = stats::differential_entropy(x);
    s.entropy = h.h;
    s.entropy_bin = h.width;
  } catch (const std::invalid_argument&) {
    s.entropy = s.entropy_bin = std::numeric_limits<double>::quiet_NaN();  // no spread: a charge at rest
  }
  return s;
}

nlohmann::json json_of(const EnergyPerKg& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"mean_J_per_kg", s.mean}, {"sd_J_per_kg", s.sd}, {"entropy", num(s.entropy)}, {"entropy_bin_J_per_kg", num(s.entropy_bin)}};
}

}  // namespace

ChargeEnergy charge_energy(const ChargeSeries& c, double from, double to) {
  if (c.mass.size() != c.n || c.inertia.size() != c.n || c.w.empty() || c.q.empty())
    throw InputError(c.source + ": charge energy needs /bodies/mass, /bodies/inertia, /bodies/orientation and /bodies/angular_velocity");
  ChargeEnergy out;
  std::vector<double> ep, ek, er, e, eall;
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    if (c.t[k] < from || c.t[k] > to) continue;
    ++out.samples;
    for (std::size_t i = 0; i < c.n; ++i) {
      if (c.instrumented[i] != 0) continue;
      const double p = -c.gravity_y * (c.pos(k, i).y() + c.mill_radius);
      const double kin = 0.5 * c.vel(k, i).squaredNorm();
      const Vec3 wb = c.attitude(k, i).conjugate() * c.spin(k, i);  // body frame
      const double rot = 0.5 * wb.dot(c.inertia[i] * wb) / c.mass[i];
      ep.push_back(p);
      ek.push_back(kin);
      er.push_back(rot);
      e.push_back(p + kin);
      eall.push_back(p + kin + rot);
    }
  }
  for (std::size_t i = 0; i < c.n; ++i) out.bodies += c.instrumented[i] == 0;
  if (out.samples < 2 || ep.size() < 2)
    throw InputError(c.source + ": charge energy: fewer than 2 per-body samples of the charge in the window");
  out.e_p = stats_of(ep);
  out.e_k = stats_of(ek);
  out.e_r = stats_of(er);
  out.e = stats_of(e);
  out.e_all = stats_of(eall);
  // Drive power: the mean of torque x omega over the output samples in the window.
  out.power_W_per_kg = std::numeric_limits<double>::quiet_NaN();
  if (!c.mill_torque.empty() && c.mill_torque.size() == c.mill_omega.size()) {
    double sum = 0, mass = 0;
    int n = 0;
    for (std::size_t k = 0; k < c.mill_t.size(); ++k)
      if (c.mill_t[k] >= from && c.mill_t[k] <= to) {
        sum += c.mill_torque[k] * c.mill_omega[k];
        ++n;
      }
    for (double m : c.mass) mass += m;
    if (n > 0 && mass > 0) out.power_W_per_kg = sum / n / mass;
  }
  return out;
}

nlohmann::json to_json(const ChargeEnergy& e) {
  return {{"definition",
           "per kg of each charge body (instrumented bodies left out), pooled over bodies and per-body samples in the "
           "window: E_p = -g_y (y + R), E_k = |v|^2/2, E_r = w.I w/(2m), E = E_p + E_k, E_all = E + E_r; entropy: "
           "differential, nats relative to 1 J/kg (histogram, Freedman-Diaconis bins, Miller-Madow term)"},
          {"bodies", e.bodies},
          {"samples", e.samples},
          {"E_p", json_of(e.e_p)},
          {"E_k", json_of(e.e_k)},
          {"E_r", json_of(e.e_r)},
          {"E", json_of(e.e)},
          {"E_all", json_of(e.e_all)},
          {"power_W_per_kg", std::isfinite(e.power_W_per_kg) ? nlohmann::json(e.power_W_per_kg) : nlohmann::json()}};
}

}  // namespace millsim::measure
