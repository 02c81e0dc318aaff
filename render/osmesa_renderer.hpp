#pragma once
// Off-screen rasteriser of a FrameScene through OSMesa (legacy fixed-function
// OpenGL, no display). Projection is the scene camera's pinhole exactly
// (glFrustum from fx, fy, cx, cy); anti-aliasing by supersampling k x k and a
// box filter, with the supersampled intrinsics chosen so that the pixel centres
// agree. docs/rendering.md.
#include <memory>

#include "frame_scene.hpp"
#include "tracker/image.hpp"

namespace millsim::render {

struct RenderOptions {
  int supersample = 3;  // k: draws at k x the size, then averages k x k blocks
  // Shadow map from the directional light: a depth pass from the light, then
  // two passes (ambient everywhere, the light added where not shadowed).
  bool shadows = true;
  int shadow_map = 2048;  // px, side of the map; at most the supersampled frame's shorter side
};

class OsMesaRenderer {
 public:
  // One OSMesa context of width x height (x supersample); throws
  // std::runtime_error when OSMesa cannot make it.
  OsMesaRenderer(int width, int height, RenderOptions opt = {});
  ~OsMesaRenderer();
  OsMesaRenderer(const OsMesaRenderer&) = delete;
  OsMesaRenderer& operator=(const OsMesaRenderer&) = delete;

  // The scene's camera must have this renderer's width and height.
  tracker::Image render(const FrameScene& scene);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim::render
