#pragma once
// The lab camera looking at a run: its pinhole (framing the mill through the
// front face), the frame times at the camera rate, each frame's image and
// ground truth, and the affine pixel -> mill-plane calibration the tracker
// needs. Shared by `millsim render` and `millsim track-validate`.
#include <array>
#include <string>
#include <vector>

#include "degradation.hpp"
#include "frame_scene.hpp"
#include "ground_truth.hpp"
#include "osmesa_renderer.hpp"

namespace millsim::render {

struct RigOptions {
  int width = 640, height = 480;
  double fps = 30;                       // Hz, camera rate
  double from = -1e300, to = 1e300;      // s, clamped to the run's span
  double distance = 1.5;                 // m, camera in front of the mill's front face
  double hfov_deg = 0;                   // 0: the shell fills 90 % of the shorter side
  RenderOptions render;
  Degradation degrade;
};

// The run's own [camera] (its resolved scene) as rig options.
RigOptions rig_options(const RunData& run);

struct RigFrame {
  int index = 0;
  double t = 0;
  tracker::Image image;
  std::vector<MarkerTruth> truth;  // visibility includes occlusion
};

// A marker counts as visible when it faces the camera, its centre is in the
// image and at least this share of its disc is not hidden by other surfaces.
constexpr double kVisibleShare = 0.5;

class CameraRig {
 public:
  // Throws InputError when the options make no sense (size, fps, empty range).
  CameraRig(const RunData& run, RigOptions opt);
  const PinholeCamera& camera() const { return cam_; }
  const std::vector<double>& times() const { return times_; }
  RigFrame frame(int index);
  // x = a u + b v + c, y = d u + e v + f for points in the plane z = z0 (m):
  // the pinhole inverted there, mill axis at the origin, y up.
  std::array<std::array<double, 3>, 2> calibration(double z0) const;
  // Mean z of a marker's centre over the frames (the plane the calibration is
  // made for), markers counted as in FrameScene::markers; the mill's front face
  // when there is no such marker.
  double marker_plane(std::size_t marker = 0) const;

 private:
  const RunData& run_;
  RigOptions opt_;
  PinholeCamera cam_;
  std::vector<double> times_;
  OsMesaRenderer renderer_;
};

// The sidecar files beside rendered footage: camera.csv (intrinsics) and a
// tracker.toml holding the calibration (read by `millsim track --config`).
// Each is written to a temporary name and renamed.
void write_camera_csv(const PinholeCamera& cam, const std::string& path);
// hue: the first marker's window (marker_hue_window).
void write_tracker_toml(const std::array<std::array<double, 3>, 2>& cal, double z0, const std::array<double, 2>& hue,
                        const std::string& path);

}  // namespace millsim::render
