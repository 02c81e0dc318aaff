#pragma once
// Before two measurand sets are set side by side (`compare`): do they describe the same
// kind of mill and body? A PVC disk at 38 % critical against an aluminium ball at 60 %
// compares nothing; the check says so in one line per difference. Each side's
// "configuration" block comes from `measure` (runs: body shape and size, charge, mill
// radius and length, planar; lab folders: mill radius, speed, lifters from meta.toml);
// published sections have none, and a key either side lacks is not checked.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace millsim::measure {

// Relative tolerances: a speed within 2 %, a radius within 1 %, a length or a diameter within 5 %.
std::vector<std::string> configuration_mismatches(const nlohmann::json& a, const nlohmann::json& b,
                                                  const std::string& name_a = "A", const std::string& name_b = "B");

}  // namespace millsim::measure
