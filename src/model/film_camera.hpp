#pragma once
// The lab camera that films the mill through its front face (thesis 3.2.4), as
// the renderer models it (docs/rendering.md): a pinhole on the mill axis. Part
// of the scene so that a run records how it is to be filmed; the simulation
// itself never reads it. Table [camera] of the scene (docs/scene-format.md).
namespace millsim {

struct FilmCameraSpec {
  int width = 640, height = 480;  // px
  double fps = 30;                // Hz
  double distance = 1.5;          // m, from the mill's front face
  double hfov_deg = 0;            // horizontal field of view; 0 = the shell fills 90 % of the shorter side
  int supersample = 1;            // anti-aliasing, k x k samples a pixel
  int shadows = 1;                // 1 = shadow map on
};

}  // namespace millsim
