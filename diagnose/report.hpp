#pragma once
// A diagnosis as a person reads it: OUT/report.html, self-contained (the PNG
// figures are embedded), beside the PNGs themselves. report.json holds the numbers.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace millsim::diagnose {

void write_report(const std::string& out, const nlohmann::json& report, const nlohmann::json& lab_measure,
                  const std::vector<nlohmann::json>& base_runs, const std::vector<nlohmann::json>& best_runs);

// RFC 4648 base64, for data: URIs.
std::string base64(const std::string& bytes);

}  // namespace millsim::diagnose
