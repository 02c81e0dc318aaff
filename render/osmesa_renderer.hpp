#pragma once
// Off-screen rasteriser of a FrameScene through OSMesa (llvmpipe, OpenGL 3.0
// compatibility profile, no display): per-fragment lighting and shadow test,
// the charge's spheres as ray-traced impostors. Projection is the scene
// camera's pinhole exactly (glFrustum from fx, fy, cx, cy); anti-aliasing by
// supersampling k x k and a box filter, with the supersampled intrinsics chosen
// so that the pixel centres agree. docs/rendering.md.
#include <memory>

#include "frame_scene.hpp"
#include "media/image.hpp"

namespace millsim::render {

struct RenderOptions {
  int supersample = 1;  // k: draws at k x the size, then averages k x k blocks
  // Shadow map from the directional light: a depth pass from the light; the
  // camera pass tests it per fragment.
  bool shadows = true;
  int shadow_map = 512;  // px, side of the map: 3.6 mm a texel over the 1.524 m mill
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

  // Share of the marker disc's sample points (a centre and two rings of 8) that
  // the last render() shows, i.e. that no other surface hides: read from that
  // frame's depth buffer, so call it right after render(scene) with the same scene.
  double visible_fraction(const FrameScene& scene, const Marker& m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim::render
