#pragma once
// Renders a run as the lab camera would film it, encodes it as the lab's video
// would be, tracks the marker in the decoded footage with the lab's tracker,
// and compares with the ground truth: detection, position error, and the
// camera measurands E_k and E_p (Eq. 3.1, 3.5) from tracked against true
// positions at the same frames. `millsim track-validate`; docs/tracker.md.
#include <string>
#include <vector>

#include "camera_rig.hpp"
#include "tracker/colour_tracker.hpp"

namespace millsim::render {

struct ValidationOptions {
  RigOptions rig;
  std::string body;             // instrumented body; "" = the first
  std::string video;            // where the footage goes; "" = a temporary file, removed
  std::string annotate_dir;     // PNGs with true and tracked centres; "" = none
  int annotate_frames = 4;      // evenly spaced, plus the frame with the largest error
  // false: the pinhole inverted in the marker's mean plane; true: the lab's way
  // without a target, the rim fitted in the first frame (radius = the mill's).
  bool rim_calibration = false;
};

struct MomentPair {
  double tracked_mean = 0, tracked_std = 0, true_mean = 0, true_std = 0;
  double mean_rel_diff = 0;  // tracked / true - 1
  int samples = 0;
};

struct ValidationResult {
  std::string body, encoder;
  int frames = 0, visible_frames = 0, found_visible = 0, found_hidden = 0, ambiguous = 0;
  double detection_rate = 0;  // found_visible / visible_frames
  double rmse_px = 0, p95_px = 0, max_px = 0;
  double rmse_mm = 0, p95_mm = 0;  // calibrated track against the true marker centre (x, y)
  double calibration_plane_z = 0;  // m; the front face with the rim calibration
  double rim_u0 = 0, rim_v0 = 0, rim_radius_px = 0, rim_rms_px = 0;  // the rim fit, when used
  MomentPair E_k, E_p;              // J
  double render_fps = 0;            // frames/s, drawing and encoding
  double decode_track_fps = 0;      // frames/s, decoding and tracking
  double track_fps = 0;             // frames/s, the tracker alone
  std::vector<std::string> annotated;  // files written
};

// Throws InputError on bad options or input.
ValidationResult validate_tracking(const RunData& run, double body_mass, const ValidationOptions& opt);

}  // namespace millsim::render
