#include "measure/spatial_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace millsim::measure {
namespace {

const Samples& find(const std::vector<Samples>& m, const std::string& name) {
  for (const auto& s : m)
    if (s.name == name) return s;
  throw std::logic_error("no measurand " + name);
}

// Value of a series at time t: the last sample at or before t (gyro runs faster than the camera).
double at(const Samples& s, double t) {
  auto it = std::upper_bound(s.t.begin(), s.t.end(), t);
  if (it == s.t.begin()) return s.x.front();
  return s.x[static_cast<std::size_t>(it - s.t.begin()) - 1];
}

}  // namespace

SpatialMaps spatial_maps(const BodySeries& b, const std::vector<Samples>& m, int bins) {
  const double R = b.mill_radius;
  plots::Grid g;
  g.nx = g.ny = bins;
  g.x0 = g.y0 = -R;
  g.x1 = g.y1 = R;
  g.v.assign(static_cast<std::size_t>(bins) * bins, 0.0);
  SpatialMaps out{g, g, g, g};
  std::vector<double> count(g.v.size(), 0.0);
  const Samples &ek = find(m, "E_k"), &er = find(m, "E_r"), &ep = find(m, "E_p");
  for (std::size_t k = 0; k < ek.t.size(); ++k) {
    // The track sample at this time (E_k is defined on the track's own times).
    auto it = std::lower_bound(b.track.t.begin(), b.track.t.end(), ek.t[k]);
    if (it == b.track.t.end()) continue;
    const Vec3& p = b.track.v[static_cast<std::size_t>(it - b.track.t.begin())];
    const int i = static_cast<int>((p.x() + R) / (2 * R) * bins), j = static_cast<int>((p.y() + R) / (2 * R) * bins);
    if (i < 0 || j < 0 || i >= bins || j >= bins) continue;
    const std::size_t c = static_cast<std::size_t>(j) * bins + i;
    count[c] += 1;
    out.e_k.v[c] += ek.x[k];
    out.e_r.v[c] += at(er, ek.t[k]);
    out.e_p.v[c] += at(ep, ek.t[k]);
  }
  const double total = std::max(1.0, static_cast<double>(ek.t.size()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t c = 0; c < count.size(); ++c) {
    out.occupancy.v[c] = count[c] > 0 ? count[c] / total : nan;
    for (plots::Grid* grid : {&out.e_k, &out.e_r, &out.e_p}) grid->v[c] = count[c] > 0 ? grid->v[c] / count[c] : nan;
  }
  return out;
}

}  // namespace millsim::measure
