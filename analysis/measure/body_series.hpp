#pragma once
// What the measurand pipeline reads about one instrumented body, whether it
// comes from a simulated run (the run's virtual instruments) or from a lab
// (logger and tracker exports): one record, so both go through the same analysis
// (the thesis's caveat, section 3.5.5).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace millsim::measure {

struct TimeSeries3 {
  std::vector<double> t;  // s, strictly increasing
  std::vector<Vec3> v;
};

// The mill's drive torque: a run's /mill/torque with /mill/part_loads, or a lab's torque.csv.
struct DriveTorque {
  std::string source;          // "run" or "torque.csv", for the JSON
  std::vector<double> t;       // s, strictly increasing
  std::vector<double> torque;  // N m, the motor's
  // The motor's share per mill part (shell, back, front), same times; empty where only
  // the motor's total is known (a lab that logs one shaft torque).
  std::vector<std::string> part_names;
  std::vector<std::vector<double>> part_torque;  // [part][sample], N m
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
  // rad/s per axis, where it is known: runs record the scene's range when the gyro
  // saturates, a lab may give meta.toml's gyro_range. Unknown, the clip fraction is
  // estimated from the data (measure/gyro_clip.hpp).
  std::optional<double> gyro_range;
  std::string gyro_range_source;  // "scene" or "meta", with gyro_range
  // Camera track: mill cross-section, origin on the mill axis, y up, x positive on
  // the side the charge is lifted; v[k].z() unused (0).
  TimeSeries3 track;         // m
  std::optional<TimeSeries3> accel_1, accel_2;  // m/s^2, specific force, body frame
  // m, body frame, from the centre of mass: where the two accelerometers sit, where known
  // (a run's scene; a lab's meta.toml accel_offsets). The gyro's bias check needs them.
  std::optional<std::array<Vec3, 2>> accel_offsets;
  std::optional<std::vector<double>> temperature_t, temperature;  // s, K
  std::optional<DriveTorque> drive_torque;
};

}  // namespace millsim::measure
