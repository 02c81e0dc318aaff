#include "measure/gyro_clip.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace millsim::measure {

GyroClip gyro_clip(const BodySeries& b, double from, double to) {
  std::vector<Vec3> w;
  w.reserve(b.gyro.t.size());
  for (std::size_t k = 0; k < b.gyro.t.size(); ++k)
    if (b.gyro.t[k] >= from && b.gyro.t[k] <= to) w.push_back(b.gyro.v[k].cwiseAbs());
  GyroClip c;
  c.samples = w.size();
  const double at = 1 - clip_rule::kAtRangeRel;
  if (b.gyro_range) {
    c.range = *b.gyro_range;
    c.range_source = b.gyro_range_source.empty() ? "meta" : b.gyro_range_source;
  } else if (!w.empty()) {
    for (int a = 0; a < 3; ++a) {
      double top = 0;
      for (const Vec3& v : w) top = std::max(top, v[a]);
      // An axis that reads 0 throughout has a "plateau" of every sample and no range.
      if (!(top > 0)) continue;
      const auto ties = std::count_if(w.begin(), w.end(), [&](const Vec3& v) { return v[a] >= top * at; });
      if (ties >= clip_rule::kPlateauFraction * w.size()) c.range = std::max(c.range.value_or(0.0), top);
    }
    c.range_source = c.range ? "plateau" : "none";
  } else {
    c.range_source = "none";
  }
  if (!c.range || w.empty()) return c;
  const double level = *c.range * at;
  std::size_t any = 0;
  std::array<std::size_t, 3> axis{0, 0, 0};
  for (const Vec3& v : w) {
    bool hit = false;
    for (int a = 0; a < 3; ++a)
      if (v[a] >= level) {
        ++axis[a];
        hit = true;
      }
    any += hit;
  }
  const double n = static_cast<double>(w.size());
  c.any_axis = any / n;
  for (int a = 0; a < 3; ++a) c.per_axis[a] = axis[a] / n;
  return c;
}

nlohmann::json to_json(const GyroClip& c) {
  return {{"range_rad_s", c.range ? nlohmann::json(*c.range) : nlohmann::json(nullptr)},
          {"range_source", c.range_source},
          {"samples", c.samples},
          {"fraction_any_axis", c.any_axis},
          {"fraction_per_axis", {c.per_axis[0], c.per_axis[1], c.per_axis[2]}}};
}

}  // namespace millsim::measure
