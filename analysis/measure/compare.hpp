#pragma once
// Two measurand sets side by side (thesis section 4.2.8): per moment, whether the
// 95 % intervals overlap and the standardized difference; per energy, distances
// between the distributions where both have them. Used by `compare`, `sweep`, `calibrate`.
#include <nlohmann/json.hpp>

#include "measure/measure_set.hpp"

namespace millsim::measure {

// The thesis's measurand order (Fig. 4-22): E_p, E_k, E_r, power; mean then sd.
extern const char* const kMoments[8][2];

nlohmann::json compare_pair(const MeasureSet& A, const MeasureSet& B);

// How many of the moments, in kMoments' order, overlap before the first that does not.
int consecutive_overlaps(const nlohmann::json& comparison);

}  // namespace millsim::measure
