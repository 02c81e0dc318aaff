#include "camera_rig.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "atomic_file.hpp"
#include "exposure.hpp"

namespace millsim::render {
namespace {

PinholeCamera rig_camera(const RunData& run, const RigOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw InputError("--size " + std::to_string(o.width) + "x" + std::to_string(o.height) + ": 16 to 8192 px a side");
  double frame_r = run.mill_radius;
  for (const MillPart& p : run.parts)
    if (p.mesh && p.kind == PartKind::shell)
      for (const Vec3& v : p.mesh->vertices) frame_r = std::max(frame_r, std::hypot(v.x(), v.y()));
  const double hfov = o.hfov_deg > 0 ? o.hfov_deg * M_PI / 180 : framing_hfov(o.width, o.height, frame_r, o.distance);
  return camera_from_hfov(o.width, o.height, hfov, o.distance, run.mill_length);
}

}  // namespace

RigOptions rig_options(const RunData& run) {
  RigOptions o;
  o.width = run.camera.width;
  o.height = run.camera.height;
  o.fps = run.camera.fps;
  o.distance = run.camera.distance;
  o.hfov_deg = run.camera.hfov_deg;
  o.render.supersample = run.camera.supersample;
  o.render.shadows = run.camera.shadows != 0;
  return o;
}

CameraRig::CameraRig(const RunData& run, RigOptions opt)
    : run_(run), opt_(opt), cam_(rig_camera(run, opt)), renderer_(opt.width, opt.height, opt.render) {
  if (!std::isfinite(opt.fps) || opt.fps <= 0 || opt.fps > 10000) throw InputError("--fps: expected a rate in (0, 10000] Hz");
  if (run.samples() == 0) throw InputError(run.file + ": no output samples");
  const double t0 = std::max(opt.from, run.time.front()), t1 = std::min(opt.to, run.time.back());
  // Frame k at t0 + k / fps, computed from k (no accumulated rounding).
  for (long k = 0;; ++k) {
    const double t = t0 + k / opt.fps;
    if (t > t1 + 1e-9) break;
    times_.push_back(t);
  }
  if (times_.empty()) throw InputError(run.file + ": no camera frame in the time range given");
}

RigFrame CameraRig::frame(int index) {
  RigFrame f;
  f.index = index;
  f.t = times_.at(static_cast<std::size_t>(index));
  CameraFrame cf = expose(renderer_, run_, f.t, cam_, opt_.degrade, index);
  f.image = std::move(cf.image);
  f.truth = ground_truth(cf.scene);
  for (std::size_t m = 0; m < f.truth.size(); ++m) {
    f.truth[m].visible_share = renderer_.visible_fraction(cf.scene, cf.scene.markers[m]);
    f.truth[m].visible = f.truth[m].visible && f.truth[m].visible_share >= kVisibleShare;
  }
  return f;
}

std::array<std::array<double, 3>, 2> CameraRig::calibration(double z0) const {
  const double D = cam_.position.z() - z0;
  return {{{D / cam_.fx, 0, -cam_.cx * D / cam_.fx}, {0, -D / cam_.fy, cam_.cy * D / cam_.fy}}};
}

double CameraRig::marker_plane(std::size_t marker) const {
  double sum = 0;
  for (double t : times_) {
    const FrameScene s = build_frame_scene_at(run_, t, cam_);
    if (marker >= s.markers.size()) return run_.mill_length;
    sum += marker_centre_world(s, s.markers[marker]).z();
  }
  return sum / times_.size();
}

void write_camera_csv(const PinholeCamera& cam, const std::string& path) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "width,height,fx_px,fy_px,cx_px,cy_px,camera_z_m,hfov_deg\n%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, cam.position.z(),
                2 * std::atan(0.5 * cam.width / cam.fx) * 180 / M_PI);
  write_text_atomic(path, buf);
}

void write_tracker_toml(const std::array<std::array<double, 3>, 2>& cal, double z0, const std::array<double, 2>& hue,
                        const std::string& path) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "# Written by millsim render: the pinhole inverted in the plane z = %.6f m\n"
                "# (the first instrumented body's marker, mean depth). Use: millsim track --config THIS\n"
                "# Its marker's hue window; a second body's yellow marker is hue_range = [45, 75].\n"
                "hue_range = [%g, %g]\n"
                "calibration = [[%.9g, %.9g, %.9g], [%.9g, %.9g, %.9g]]\n",
                z0, hue[0], hue[1], cal[0][0], cal[0][1], cal[0][2], cal[1][0], cal[1][1], cal[1][2]);
  write_text_atomic(path, buf);
}

}  // namespace millsim::render
