#pragma once
// Colour-marker tracker (thesis section 3.2.4): threshold the frame in HSV,
// group the marker-coloured pixels into blobs, keep blobs of marker size and
// shape, and follow one of them from frame to frame. Pixel coordinates (u, v):
// u to the right, v down, the centre of pixel (column i, row j) at (i, j).
// docs/tracker.md has the algorithm, the config keys and the limits.
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "media/frame_source.hpp"
#include "media/image.hpp"

namespace millsim::tracker {

struct TrackerConfig {
  // Hue window in degrees [0, 360]; hue_min > hue_max wraps through 0 (red).
  // The default is the lab's blue patch; fluorescent yellow is about [45, 75].
  double hue_min = 190, hue_max = 260;
  double min_saturation = 0.35;  // 0..1; low so that shadows, which darken but keep hue, pass
  double min_value = 0.15;       // 0..1; low for the same reason, above the dark mill interior
  int min_area = 20;             // px, mask pixels of one blob
  int max_area = 200000;         // px
  double max_aspect = 3.0;       // >= 1, ratio of the blob's principal axes
  double gate = 40;              // px, largest frame-to-frame step of the marker
  // (x, y) in m = [[a, b, c], [d, e, f]] * (u, v, 1); identity keeps pixels.
  std::array<std::array<double, 3>, 2> calibration{{{1, 0, 0}, {0, 1, 0}}};
};

// Reads a TOML file of the keys above (all optional, defaults as above).
// Unknown keys and bad values are InputError "FILE:LINE: key: what".
TrackerConfig read_tracker_config(const std::string& file);

struct Blob {
  double u = 0, v = 0;        // px, soft-weighted centroid
  int area = 0;               // px in the mask
  double aspect = 1;          // principal-axis ratio of the mask
  bool touches_edge = false;  // mask reaches the image border: (u, v) is the visible part's centroid
};

// Every blob in the frame that passes the size and shape filters, in raster
// order of their first pixel.
std::vector<Blob> detect_blobs(const Image& img, const TrackerConfig& cfg);

enum class Status { found, lost, ambiguous, corrected };
const char* status_name(Status s);

struct FrameResult {
  int frame = 0;
  double t = 0;
  Status status = Status::lost;
  double u = NAN, v = NAN;  // px; set only for found and corrected
  bool at_edge = false;     // found on a blob cut by the image border
  int candidates = 0;       // blobs that passed the filters
};

// Frame index (0-based, in source order) -> corrected (u, v) in px.
using Corrections = std::map<int, std::array<double, 2>>;
// CSV with columns frame, x_px, y_px (the lab CSV rules: docs/lab-data-format.md).
// frame must be a whole number >= 0 and appear once. `line_of`, if given,
// gets the file line of each frame's row, for check_corrections_in_frame.
Corrections read_corrections(const std::string& file, std::map<int, int>* line_of = nullptr);

// The frame size is known only once the first frame is read: throws InputError
// "FILE:LINE: correction (x, y) px of frame K is outside the W x H px frame"
// for the first correction not in [0, W) x [0, H) (NaN included).
void check_corrections_in_frame(const Corrections& c, const std::map<int, int>& line_of, const std::string& file,
                                int width, int height);

// Frame-to-frame association. The previous position is that of the frame just
// before, if it had one: after a lost or ambiguous frame the marker is looked
// for afresh, since the gate no longer bounds how far it moved.
class ColourTracker {
 public:
  explicit ColourTracker(TrackerConfig cfg, Corrections corrections = {});
  FrameResult process(const Image& img, double t);
  const TrackerConfig& config() const { return cfg_; }

 private:
  TrackerConfig cfg_;
  Corrections corr_;
  int frame_ = 0;
  bool have_prev_ = false;
  double pu_ = 0, pv_ = 0;
};

// Runs the tracker over every frame of `src`. Throws InputError when a
// correction names a frame the source does not have.
std::vector<FrameResult> track(FrameSource& src, const TrackerConfig& cfg, const Corrections& corrections = {});

}  // namespace millsim::tracker
