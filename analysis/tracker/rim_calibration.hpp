#pragma once
// Pixel -> mill calibration from the mill's rim in the frame, as the lab makes
// it when no calibration target was filmed: the front edge of the shell is a
// circle of known radius (0.762 m for the 1.524 m mill) around the mill axis,
// and the camera looks along the axis, so the circle fitted to the rim gives
// the axis (its centre) and the scale (known radius / radius in px) of the
// rim's plane. docs/tracker.md, "Calibration from the rim".
#include <array>

#include "media/image.hpp"

namespace millsim::tracker {

struct RimFit {
  double u0 = 0, v0 = 0, radius_px = 0;  // circle in px
  double rms_px = 0;                      // residual of the edge points used
  int points = 0;                         // edge points kept (of 720 rays)
};

// Finds the rim as the outermost edge between the lit mill and the dark
// surround along 720 rays from the bright region's centroid, then fits a
// circle (algebraic fit, then geometric refinement with outliers beyond
// 3 px dropped). Throws InputError (no file: the caller prefixes it) when the
// frame shows no rim: no dark surround, or too few edge points.
RimFit fit_rim(const Image& img);

// x = a u + b v + c, y = d u + e v + f: the axis at the origin, y up, x to the right.
std::array<std::array<double, 3>, 2> rim_calibration(const RimFit& fit, double rim_radius_m);

}  // namespace millsim::tracker
