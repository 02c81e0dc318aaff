#pragma once
// The gyro's zero, checked against the accelerometer pair (docs/measurands.md, The
// gyro's bias from the accelerometers). Two accelerometers on one rigid body read, in
// their difference, f_2 - f_1 = alpha x d + w x (w x d), d = r_2 - r_1: gravity and the
// centre's acceleration cancel, and along d the difference is -|d| |w_perp|^2, the
// centripetal pull of the spin across d, whatever the spin's sign. A gyro that reads
// w + b instead gives |w_perp + b_perp|^2 = |w_perp|^2 + 2 b_perp . w_perp + |b_perp|^2,
// so regressing the pair's reading on the gyro's square and on the gyro itself finds b
// across d. A bias on the spin axis otherwise hides in the seed scatter of the mean spin
// (docs/diagnosis.md, gyro_bias).
#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"

namespace millsim::measure {

struct GyroAccelBias {
  std::string error;           // why nothing was estimated (no accelerometers, no offsets, too few samples)
  std::size_t samples = 0;     // accelerometer samples used
  Vec3 d_hat = Vec3::Zero();   // unit, body frame: the pair's baseline r_2 - r_1
  double baseline = 0;         // m, |d| as the fit finds it: a check against the offsets' own |d|
  double offsets_baseline = 0; // m, |r_2 - r_1| from the offsets
  // The bias across d, per body axis that lies across it (within 10 degrees); an axis
  // along d has none: the pair cannot see a bias about its own baseline.
  std::array<std::optional<double>, 3> bias;
};

// Over the accelerometer samples with t in [from, to] at which the gyro (linearly
// interpolated to the sample's time) is below its range on every axis and neither
// accelerometer sits at its largest reading on any axis (a clipped sensor's plateau).
// d = r_2 - r_1 from b.accel_offsets (the baseline's direction must be known: one
// estimated from the data is a few degrees off, and the spin's pull along the error
// then reads as a bias of 0.1 rad/s). y = (f_2 - f_1) . d_hat fitted on
// u = |w_g|^2 - (w_g . d_hat)^2, w_g . e_1, w_g . e_2 and 1, with e_1, e_2 across d, by
// instrumental variables (the same four built from the mean of the gyro's samples just
// before and just after, whose noise is independent of the sample's own):
// |d| = -beta_u and b . e_i = -beta_i / (2 beta_u).
GyroAccelBias gyro_accel_bias(const BodySeries& b, double from, double to);

nlohmann::json to_json(const GyroAccelBias& g);

}  // namespace millsim::measure
