#pragma once
// Ground truth of the rendered frames: each marker's true centre, projected with
// the very pinhole the renderer uses, and whether the camera can see it.
#include <string>
#include <vector>

#include "frame_scene.hpp"

namespace millsim::render {

struct MarkerTruth {
  std::string name;      // instrumented body
  double u = 0, v = 0;   // px, pinhole projection of the marker centre
  double x = 0, y = 0, z = 0;  // m, marker centre in the world (the mill's non-rotating frame)
  // The marker faces the camera (its outward normal points to the camera's
  // side of its plane) and its centre projects inside the image. ground_truth()
  // does not test occlusion; CameraRig adds it from the rendered depth.
  bool visible = false;
  double visible_share = 1;  // share of the disc no other surface hides (CameraRig)
};

std::vector<MarkerTruth> ground_truth(const FrameScene& s);

}  // namespace millsim::render
