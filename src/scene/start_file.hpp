#pragma once
// Start files: a CSV of charge positions (another code's settled bed) or a
// millsim run file whose last output sample starts a new run (charge.start_file,
// `millsim run --restart`). Every error is one InputError line that begins with
// the file and names the row, the body or the column.
#include <string>
#include <vector>

#include "model/model.hpp"

namespace millsim {

// Header names the columns, in any order: x,y,z required; vx,vy,vz (m/s),
// wx,wy,wz (rad/s, world) and qw,qx,qy,qz (body frame -> world) optional, each
// group whole. One row per body, numbers only.
StartState read_start_csv(const std::string& path);

// The last sample of /bodies/{position,velocity,angular_velocity,orientation}
// of a run file, and what the file says each body is.
struct RunStart {
  StartState state;  // every body of the file, csv = false
  std::vector<std::string> shape;
  std::vector<double> radius, length;  // m
  std::vector<bool> instrumented;
  double time = 0;        // s, of that sample
  double mill_angle = 0;  // rad, of that sample
  double mill_radius = 0, mill_length = 0;  // m, the run's mill
};
RunStart read_run_start(const std::string& path);

// charge.start_file: a CSV, or a run file (.h5) whose charge bodies are used;
// the entry count must equal `count`; a run file's mill must be m's (mill.radius,
// mill.length, already read) and its bodies `charge`'s shape and size.
StartState read_charge_start(const std::string& path, const MillModel& m, const BodyModel& charge, int count);

// --restart: every body of m starts from the run file's last sample. Refuses a
// file whose mill, body count, roles, shapes, radii or lengths differ from the
// scene's, or a scene that already gives charge.start_file. Returns what the
// file held (its state copied into m.start).
RunStart restart_from(const std::string& path, MillModel& m);

}  // namespace millsim
