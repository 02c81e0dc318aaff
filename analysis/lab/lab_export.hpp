#pragma once
// Writes a BodySeries as a lab folder (docs/lab-data-format.md): a run's virtual
// instruments exported exactly as a lab would export its logger and tracker, so
// `measure` on the folder and on the run must agree -- the one-code-path check.
#include <string>

#include "measure/body_series.hpp"

namespace millsim::lab {

// Writes into `folder` (created; written under a temporary name and renamed when complete).
void export_lab(const measure::BodySeries& b, const std::string& folder);

}  // namespace millsim::lab
