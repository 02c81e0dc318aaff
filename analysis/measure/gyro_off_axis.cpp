#include "measure/gyro_off_axis.hpp"

#include <cmath>

namespace millsim::measure {

namespace {

// Two moments count as equal within 2 %: a tabled inertia is rounded to a few digits,
// and a disk's axial moment differs from its transverse ones by far more (tens of %).
bool equal_moments(double a, double b) { return std::abs(a - b) <= 0.02 * std::max(std::abs(a), std::abs(b)); }

}  // namespace

GyroOffAxis gyro_off_axis(const BodySeries& b, double from, double to) {
  GyroOffAxis o;
  const Vec3 d = b.inertia.diagonal();
  for (int a = 0; a < 3; ++a) {
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    if (equal_moments(d[i], d[j]) && !equal_moments(d[a], d[i])) o.axis = a;
  }
  double sum = 0;
  for (std::size_t k = 0; k < b.gyro.t.size(); ++k) {
    if (b.gyro.t[k] < from || b.gyro.t[k] > to) continue;
    ++o.samples;
    if (!o.axis) continue;
    const Vec3& w = b.gyro.v[k];
    sum += w.squaredNorm() - w[*o.axis] * w[*o.axis];
  }
  o.rms = o.axis && o.samples ? std::sqrt(sum / o.samples) : std::nan("");
  return o;
}

nlohmann::json to_json(const GyroOffAxis& o) {
  nlohmann::json j = {{"samples", o.samples}};
  if (!o.axis) {
    j["error"] = "the body has no axis of symmetry (three equal or three distinct principal moments)";
    return j;
  }
  j["symmetry_axis"] = *o.axis;
  j["rms_rad_s"] = std::isfinite(o.rms) ? nlohmann::json(o.rms) : nlohmann::json(nullptr);
  return j;
}

}  // namespace millsim::measure
