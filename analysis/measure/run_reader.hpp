#pragma once
#include <string>
#include <vector>

#include "measure/body_series.hpp"

namespace millsim::measure {

// Reads one instrumented body's virtual instruments from a run file (nothing of
// the simulator is needed). body "" = the first one. Throws InputError naming
// the file when the run has no such body or it carries no gyro and camera.
BodySeries read_run(const std::string& path, const std::string& body = "");

// Names of the bodies with instruments in a run file.
std::vector<std::string> instrumented_bodies(const std::string& path);

}  // namespace millsim::measure
