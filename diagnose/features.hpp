#pragma once
// The measurands a diagnosis compares, as one flat vector read from a measure
// JSON (the shape `millsim measure --json` writes), the same reader for a lab
// folder, a published table and a run. A measurand the JSON lacks is simply
// absent: the diagnosis uses those both sides have and says which.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace millsim::diagnose {

struct Feature {
  std::string name;   // "E_k.mean", "zones.cascade", "torque.mean_Nm", ...
  std::string group;  // "energy", "zones", "track", "gyro", "torque": for reports
  double value;
};

// Every measurand the JSON holds, in a fixed order. Kurtosis enters as its log
// (it is strictly positive and, over seeds, heavy-tailed); quantiles 10, 50, 90 %.
std::vector<Feature> features(const nlohmann::json& measure);
std::map<std::string, double> feature_map(const nlohmann::json& measure);

// The measurands whose name starts with one of the thesis's four energies, the
// eight moments of Table 4-7 first (the thesis's model order).
bool is_thesis_moment(const std::string& name);

// The window a measure JSON covers (s): the noise of a mean scales with 1/length.
// For a record measured in pieces, the pieces' total length.
double window_length(const nlohmann::json& measure);

// A lab record longer than the library's runs, measured the way the library measures:
// cut into `count` pieces of `length` s from `from` on, every measurand averaged over
// them (docs/diagnosis.md, The lab's own noise). Estimators of a finite record
// depend on its length (a spectrum line's amplitude carries the broadband noise
// under it, an sd of a correlated series is biased low), so a 300 s record set
// against 60 s runs would show gaps that are only the difference in length. Adds
// "pieces" to `measure`: {length_s, count, from_s, features: {name: mean},
// per_piece: [{name: value}]}. diagnose takes the means again under the piece rule
// (robust.hpp); the plain means stay for a reader.
void add_pieces(nlohmann::json& measure, const std::vector<nlohmann::json>& piece_measures, double from, double length);

// Each piece's measurands, those the means hold; empty for a record not in pieces.
std::vector<std::map<std::string, double>> per_piece(const nlohmann::json& measure);

}  // namespace millsim::diagnose
