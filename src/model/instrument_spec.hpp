#pragma once
// The virtual instruments carried by an instrumented body (thesis section 3.2,
// Table 4-1). Present only when the scene gives the sub-table.
#include <array>
#include <optional>

#include "core/types.hpp"

namespace millsim {

struct GyroSpec {
  double rate = 1000;          // Hz, 300 .. 10,000
  bool noise = true;
  double noise_sd = 0.0989;    // rad/s, Gaussian (Table 4-1)
  Vec3 bias = Vec3::Zero();    // rad/s
  bool saturate = true;
  double range = 5.23;         // rad/s, per axis (Table 4-1)
};

struct AccelSpec {
  double rate = 1000;          // Hz
  std::array<Vec3, 2> offsets{Vec3(0.025, 0, 0), Vec3(-0.025, 0, 0)};  // m, body frame
  bool noise = true;
  double noise_sd = 0.02;      // m/s^2
  bool saturate = true;
  double range = 156.9;        // m/s^2 per axis (16 g)
};

struct ThermalSpec {
  double rate = 10;            // Hz of the output
  double heat_capacity = 1054; // J/K (1.17 kg of aluminium at 900 J/(kg K))
  double loss = 0.5;           // W/K to the surroundings
  double ambient = 293.15;     // K, also the start temperature
  double share = 0.5;          // fraction of the heat dissipated at its contacts that enters the body
};

struct CameraSpec {
  double rate = 30;            // Hz (section 3.2.4)
  double noise_sd = 0;         // m, per coordinate
};

struct InstrumentSpec {
  int body = 0;
  std::optional<GyroSpec> gyro;
  std::optional<AccelSpec> accel;
  std::optional<ThermalSpec> thermal;
  std::optional<CameraSpec> camera;
};

}  // namespace millsim
