#pragma once
// The comparison's outputs in OUT/report (docs/2d-vs-3d.md): points.csv (every quantity
// per configuration and speed with its interval over seeds), runs.csv, transitions.csv,
// report.json, and the figures: curves.png (the thesis's Fig. 5-6 for every
// configuration), charge.png (centrifuged fraction, power, toe and shoulder),
// profiles.png (time-averaged charge occupancy) and transitions.png (against Table 5-1).
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "configs/plan.hpp"
#include "configs/run_values.hpp"

namespace millsim::configs {

// runs[config name]; writes every file under a temporary name and renames it. Returns report.json.
nlohmann::json write_report(const ComparePlan& plan, const std::map<std::string, std::vector<RunValues>>& runs,
                            const std::string& out_dir);

}  // namespace millsim::configs
