#pragma once
// What the measurand pipeline reads about one instrumented body, whether it
// comes from a simulated run (the run's virtual instruments) or from a lab
// (logger and tracker exports): one record, so both go through the same analysis
// (the thesis's caveat, section 3.5.5).
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace millsim::measure {

struct TimeSeries3 {
  std::vector<double> t;  // s, strictly increasing
  std::vector<Vec3> v;
};

struct BodySeries {
  std::string source;        // file or folder it came from, for messages
  std::string body;          // body name
  double mass = 0;           // kg
  Mat3 inertia = Mat3::Zero();  // kg m^2, body frame (the gyro's axes)
  double mill_radius = 0;    // m, inner radius
  double mill_speed_percent = 0;  // percent of N_c = sqrt(g/R)
  int lifters = 0;
  double camera_rate = 30;   // Hz

  TimeSeries3 gyro;          // rad/s, body frame, as measured (noise, saturation)
  // Runs only: the body's angular velocity itself, what a perfect gyro would read. The
  // lab has no such series; it shows what the instrument's range and noise hide.
  std::optional<TimeSeries3> gyro_truth;
  // Camera track: mill cross-section, origin on the mill axis, y up, x positive on
  // the side the charge is lifted; v[k].z() unused (0).
  TimeSeries3 track;         // m
  std::optional<TimeSeries3> accel_1, accel_2;  // m/s^2, specific force, body frame
  std::optional<std::vector<double>> temperature_t, temperature;  // s, K
};

}  // namespace millsim::measure
