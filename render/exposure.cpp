#include "exposure.hpp"

#include <vector>

namespace millsim::render {

CameraFrame expose(OsMesaRenderer& renderer, const RunData& run, double t, const PinholeCamera& cam,
                   const Degradation& d, int frame) {
  CameraFrame out;
  out.scene = build_frame_scene_at(run, t, cam);
  const int n = d.blur_s > 0 ? std::max(1, d.blur_subframes | 1) : 1;
  if (n == 1) {
    out.image = renderer.render(out.scene);
  } else {
    // The middle sub-frame (at t) is drawn last, so the occlusion probe reads its depth.
    std::vector<int> acc;
    for (int i = 0; i < n; ++i) {
      const int k = i < n / 2 ? i : i == n - 1 ? n / 2 : i + 1;
      const double ts = t + d.blur_s * ((k + 0.5) / n - 0.5);
      const tracker::Image img = k == n / 2 ? renderer.render(out.scene) : renderer.render(build_frame_scene_at(run, ts, cam));
      if (acc.empty()) acc.assign(img.rgb.size(), 0);
      for (std::size_t j = 0; j < acc.size(); ++j) acc[j] += img.rgb[j];
      if (i == n - 1) out.image = img;
    }
    for (std::size_t j = 0; j < acc.size(); ++j) out.image.rgb[j] = static_cast<std::uint8_t>((2 * acc[j] + n) / (2 * n));
  }
  apply_sensor(out.image, d, frame);
  return out;
}

}  // namespace millsim::render
