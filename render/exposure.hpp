#pragma once
// One camera frame of a run: the scene at the frame time, or, with motion blur,
// the mean of sub-frames spread evenly over an exposure centred on it; then the
// sensor's gain, white balance and noise (degradation.hpp).
#include "degradation.hpp"
#include "frame_scene.hpp"
#include "osmesa_renderer.hpp"

namespace millsim::render {

struct CameraFrame {
  tracker::Image image;
  FrameScene scene;  // at the frame time; the renderer's depth buffer holds this one
};

CameraFrame expose(OsMesaRenderer& renderer, const RunData& run, double t, const PinholeCamera& cam,
                   const Degradation& d, int frame);

}  // namespace millsim::render
