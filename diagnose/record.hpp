#pragma once
// A record (a lab folder or a run file) measured the way the library measures its
// runs: a record at least twice the library's window is cut into pieces that long
// from its window's start and every measurand averaged over them (features.hpp,
// add_pieces; docs/diagnosis.md, The lab's own noise). The same code for a lab and
// for the library's long base runs, so both sides of the slow-noise estimate mean
// the same thing.
#include <string>
#include <vector>

#include "measure/measure_set.hpp"

namespace millsim::diagnose {

// `piece` is the library's window (s); `pieces` false measures the record whole.
// `body` names the instrumented body in a run file ("" = the first).
// `each`, when given, receives every piece's own measure JSON in order.
measure::MeasureSet measure_record(const std::string& spec, double piece, bool pieces, const std::string& body = "",
                                   std::vector<nlohmann::json>* each = nullptr);

}  // namespace millsim::diagnose
