#pragma once
// How much the instrumented body turns about the axes across its own symmetry axis:
// a disk in a short mill rocks out of the plane, and its contacts brake that rocking.
// The rocking is slow (about 1 rad/s), where a viscous rolling law brakes little and a
// constant one fully, so this measurand tells the two apart where the energies do not
// (docs/measurands.md, Rocking; docs/diagnosis.md).
#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "measure/body_series.hpp"

namespace millsim::measure {

struct GyroOffAxis {
  std::optional<int> axis;  // the body-frame axis of symmetry; none for a body without one (a sphere)
  std::size_t samples = 0;  // gyro samples in the window
  double rms = 0;           // rad/s, sqrt(mean(w_i^2 + w_j^2)) over the two other axes (NaN without an axis)
};

// The symmetry axis is the principal axis whose moment stands apart from the two
// equal ones (within 2 %, the inertia's diagonal in the gyro's frame). Over the gyro
// samples with t in [from, to], as measured (noise and clip included, like every
// measurand of the record).
GyroOffAxis gyro_off_axis(const BodySeries& b, double from, double to);

nlohmann::json to_json(const GyroOffAxis& o);

}  // namespace millsim::measure
