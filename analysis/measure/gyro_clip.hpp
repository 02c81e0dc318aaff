#pragma once
// How much of the gyro's reading sits at its range (docs/measurands.md, Gyro clipping):
// a clipped axis reads the range, not the rate, so E_r from it is short by an unknown
// amount, and the fraction of such samples says how much of E_r to trust.
#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"

namespace millsim::measure {

namespace clip_rule {
// A clipped sample is the range itself, up to the round trip through a text file or
// float32: a relative 1e-6 is far above that and far below any gyro's noise.
inline constexpr double kAtRangeRel = 1e-6;
// Without a known range, an axis whose largest |w| is shared by at least 1 % of the
// samples is taken as clipped there: a reading that is not clipped reaches its top at
// one sample or a few, so a flat top that wide is the range. (A noise-free gyro on a
// body at rest has one too; a lab's gyro is never noise-free.)
inline constexpr double kPlateauFraction = 0.01;
}  // namespace clip_rule

struct GyroClip {
  std::optional<double> range;  // rad/s per axis
  std::string range_source;     // "scene", "meta", "plateau" or "none"
  std::size_t samples = 0;      // gyro samples in the window
  double any_axis = 0;          // fraction with at least one axis at the range
  std::array<double, 3> per_axis{0, 0, 0};
};

// Over the gyro samples with t in [from, to]. The range is b.gyro_range where known,
// else the plateau estimate: the largest per-axis max |w| that is a plateau (the range
// is one number for all axes; an axis that never reaches it has nothing clipped).
GyroClip gyro_clip(const BodySeries& b, double from, double to);

nlohmann::json to_json(const GyroClip& c);

}  // namespace millsim::measure
