#pragma once
// Output of a tracker run: track.csv in the lab-import format
// (docs/lab-data-format.md: header t,x,y, metres in the mill cross-section,
// rows only for frames with a position) and, beside it, STEM_status.csv
// (track_status.csv for track.csv) with every frame: frame,t,u_px,v_px,status,edge.
#include <array>
#include <string>
#include <vector>

#include "tracker/colour_tracker.hpp"

namespace millsim::tracker {

using Calibration = std::array<std::array<double, 3>, 2>;

// The sidecar's path for a track file: same folder, "_status" after the stem.
std::string status_path(const std::string& track_csv);

// Writes both files, each to a temporary name first and then renamed, so a
// crash never leaves a half-written track for the importer. Throws InputError
// naming the file when it cannot be written.
void write_track(const std::vector<FrameResult>& frames, const Calibration& cal, const std::string& track_csv);

}  // namespace millsim::tracker
