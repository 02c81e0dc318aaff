#include "measure/drive_torque.hpp"

#include <limits>

#include "core/error.hpp"

namespace millsim::measure {

DriveTorqueMean drive_torque_mean(const BodySeries& b, double from, double to) {
  if (!b.drive_torque) throw InputError(b.source + ": no drive torque");
  const DriveTorque& d = *b.drive_torque;
  DriveTorqueMean m;
  m.source = d.source;
  double sum = 0;
  std::vector<double> part(d.part_torque.size(), 0.0);
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    if (d.t[k] < from || d.t[k] > to) continue;
    ++m.samples;
    sum += d.torque[k];
    for (std::size_t p = 0; p < part.size(); ++p) part[p] += d.part_torque[p][k];
  }
  if (m.samples == 0) throw InputError(b.source + ": no drive-torque samples in the window");
  m.mean = sum / m.samples;
  // A share of a zero mean (an idle mill) has no meaning: null in the JSON.
  for (std::size_t p = 0; p < part.size(); ++p)
    m.shares.emplace_back(d.part_names[p],
                          m.mean != 0 ? part[p] / m.samples / m.mean : std::numeric_limits<double>::quiet_NaN());
  return m;
}

nlohmann::json to_json(const DriveTorqueMean& d) {
  nlohmann::json shares = nlohmann::json::object();
  for (const auto& [name, s] : d.shares) shares[name] = s;
  return {{"mean_Nm", d.mean}, {"shares", shares}, {"source", d.source}, {"samples", d.samples}};
}

}  // namespace millsim::measure
