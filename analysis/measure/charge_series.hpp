#pragma once
// The whole charge of a run, as the run file holds it (/bodies/*, docs/output-format.md):
// read once, so charge motion, charge energy and centrifuging share one read of the
// largest series in the file.
#include <string>
#include <vector>

#include "core/types.hpp"

namespace millsim::measure {

struct ChargeSeries {
  std::string source;             // the run file, for messages
  std::size_t n = 0;              // bodies
  std::vector<double> t;          // s, the per-body series' clock (/bodies/time)
  std::vector<double> x, v, w, q; // [T][N][3] (q: [T][N][4], w x y z, body frame -> world)
  std::vector<double> mass, radius, instrumented;
  std::vector<Mat3> inertia;      // kg m^2, body frame
  std::vector<double> mill_angle; // rad, /mill/angle at the per-body samples
  std::vector<double> mill_t, mill_omega, mill_torque;  // /time, /mill/omega, /mill/torque
  double mill_radius = 0;         // m
  double gravity_y = -9.81;       // m/s^2 (gravity is along y in a mill)
  bool planar = false;

  Vec3 pos(std::size_t k, std::size_t i) const { return Vec3(x[3 * (k * n + i)], x[3 * (k * n + i) + 1], x[3 * (k * n + i) + 2]); }
  Vec3 vel(std::size_t k, std::size_t i) const { return Vec3(v[3 * (k * n + i)], v[3 * (k * n + i) + 1], v[3 * (k * n + i) + 2]); }
  Vec3 spin(std::size_t k, std::size_t i) const { return Vec3(w[3 * (k * n + i)], w[3 * (k * n + i) + 1], w[3 * (k * n + i) + 2]); }
  Quat attitude(std::size_t k, std::size_t i) const {
    const double* p = &q[4 * (k * n + i)];
    return Quat(p[0], p[1], p[2], p[3]);
  }
};

// Throws InputError naming the file when the run has no per-body series (output.charge = "none").
ChargeSeries read_charge_series(const std::string& run);

}  // namespace millsim::measure
