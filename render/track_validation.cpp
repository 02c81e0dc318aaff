#include "track_validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <unistd.h>

#include "core/error.hpp"
#include "media/png_io.hpp"
#include "media/video_source.hpp"
#include "media/video_writer.hpp"
#include "tracker/rim_calibration.hpp"

namespace fs = std::filesystem;

namespace millsim::render {
namespace {

constexpr double kG = 9.81;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double percentile95(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = 0.95 * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double w = pos - i;
  return i + 1 < v.size() ? (1 - w) * v[i] + w * v[i + 1] : v[i];
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0 : std::sqrt(s / v.size());
}

void mean_std(const std::vector<double>& v, double& mean, double& sd) {
  mean = sd = 0;
  if (v.empty()) return;
  for (double x : v) mean += x;
  mean /= v.size();
  for (double x : v) sd += (x - mean) * (x - mean);
  sd = v.size() > 1 ? std::sqrt(sd / (v.size() - 1)) : 0;
}

MomentPair moments(const std::vector<double>& tracked, const std::vector<double>& truth) {
  MomentPair m;
  mean_std(tracked, m.tracked_mean, m.tracked_std);
  mean_std(truth, m.true_mean, m.true_std);
  m.mean_rel_diff = m.true_mean != 0 ? m.tracked_mean / m.true_mean - 1 : 0;
  m.samples = static_cast<int>(tracked.size());
  return m;
}

// Truth as a green cross, the tracked centre as a red ring.
void annotate(tracker::Image& img, double tu, double tv, bool have_track, double u, double v) {
  auto put = [&](int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    std::uint8_t* p = img.at(x, y);
    p[0] = r, p[1] = g, p[2] = b;
  };
  const int cu = static_cast<int>(std::lround(tu)), cv = static_cast<int>(std::lround(tv));
  for (int d = -7; d <= 7; ++d) {
    put(cu + d, cv, 0, 255, 0);
    put(cu, cv + d, 0, 255, 0);
  }
  if (!have_track) return;
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * M_PI * k / 64;
    put(static_cast<int>(std::lround(u + 10 * std::cos(a))), static_cast<int>(std::lround(v + 10 * std::sin(a))), 255, 0, 0);
  }
}

}  // namespace

ValidationResult validate_tracking(const RunData& run, double body_mass, const ValidationOptions& opt) {
  ValidationResult res;
  CameraRig rig(run, opt.rig);
  const int n = static_cast<int>(rig.times().size());
  if (n < 2) throw InputError(run.file + ": fewer than two camera frames in the time range");

  // Which marker: the n-th instrumented body's.
  const FrameScene first = build_frame_scene_at(run, rig.times().front(), rig.camera());
  int mi = -1;
  for (std::size_t m = 0; m < first.markers.size(); ++m)
    if (opt.body.empty() || first.markers[m].name == opt.body) {
      mi = static_cast<int>(m);
      break;
    }
  if (mi < 0)
    throw InputError(run.file + (opt.body.empty() ? ": no instrumented body to track"
                                                  : ": --body " + opt.body + ": no such instrumented body"));
  const Marker& marker = first.markers[mi];
  res.body = marker.name;

  // The calibration the lab would make: the pinhole inverted in the marker's mean plane.
  const double z0 = rig.marker_plane(static_cast<std::size_t>(mi));
  res.calibration_plane_z = z0;
  tracker::TrackerConfig cfg;
  const auto hue = marker_hue_window(marker.colour);
  cfg.hue_min = hue[0];
  cfg.hue_max = hue[1];
  cfg.calibration = rig.calibration(z0);

  // 1. Render and encode.
  std::string video = opt.video;
  const bool temp_video = video.empty();
  if (temp_video)
    video = (fs::temp_directory_path() / ("millsim-track-validate-" + std::to_string(::getpid()) + ".mp4")).string();
  std::vector<MarkerTruth> truth(n);
  {
    VideoOptions vo;
    vo.crf = opt.rig.degrade.crf;
    VideoWriter writer(video, opt.rig.width, opt.rig.height, opt.rig.fps, vo);
    res.encoder = writer.encoder();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      RigFrame f = rig.frame(i);
      truth[i] = f.truth.at(mi);
      writer.write(f.image);
    }
    writer.close();
    res.render_fps = n / seconds_since(t0);
  }

  // 2. Decode and track, as `millsim track` does.
  std::vector<tracker::FrameResult> track;
  std::map<int, tracker::Image> keep;  // frames to annotate
  std::vector<int> wanted;
  for (int k = 0; k < opt.annotate_frames; ++k) wanted.push_back(static_cast<int>((k + 0.5) * n / opt.annotate_frames));
  int worst_frame = -1;
  double worst = -1;
  tracker::Image worst_img;
  {
    tracker::VideoSource src(video, opt.rig.fps);
    tracker::ColourTracker tr(cfg);
    tracker::Image img;
    double t = 0;
    bool first = true;
    const auto t0 = std::chrono::steady_clock::now();
    double tracking_s = 0;
    while (src.next(img, t)) {
      if (first && opt.rim_calibration) {
        const tracker::RimFit fit = tracker::fit_rim(img);
        cfg.calibration = tracker::rim_calibration(fit, run.mill_radius);
        tr = tracker::ColourTracker(cfg);
        res.rim_u0 = fit.u0, res.rim_v0 = fit.v0, res.rim_radius_px = fit.radius_px;
        res.rim_rms_px = fit.rms_px;
        res.calibration_plane_z = run.mill_length;
      }
      first = false;
      const auto p0 = std::chrono::steady_clock::now();
      const tracker::FrameResult r = tr.process(img, t);
      tracking_s += seconds_since(p0);
      const int i = r.frame;
      track.push_back(r);
      if (i >= n) continue;
      if (!opt.annotate_dir.empty()) {
        if (std::find(wanted.begin(), wanted.end(), i) != wanted.end()) keep[i] = img;
        if (truth[i].visible && r.status == tracker::Status::found) {
          const double e = std::hypot(r.u - truth[i].u, r.v - truth[i].v);
          if (e > worst) worst = e, worst_frame = i, worst_img = img;
        }
      }
    }
    res.decode_track_fps = track.size() / seconds_since(t0);
    res.track_fps = track.size() / tracking_s;
  }
  if (temp_video) fs::remove(video);
  if (static_cast<int>(track.size()) != n)
    throw InputError(video + ": decoded " + std::to_string(track.size()) + " frames, rendered " + std::to_string(n));

  // 3. Compare.
  res.frames = n;
  std::vector<double> err_px, err_mm;
  auto to_mill = [&](double u, double v, double& x, double& y) {
    x = cfg.calibration[0][0] * u + cfg.calibration[0][1] * v + cfg.calibration[0][2];
    y = cfg.calibration[1][0] * u + cfg.calibration[1][1] * v + cfg.calibration[1][2];
  };
  std::vector<char> usable(n, 0);
  std::vector<double> tx(n), ty(n);
  for (int i = 0; i < n; ++i) {
    const bool found = track[i].status == tracker::Status::found;
    res.ambiguous += track[i].status == tracker::Status::ambiguous;
    if (!truth[i].visible) {
      res.found_hidden += found;
      continue;
    }
    ++res.visible_frames;
    if (!found) continue;
    ++res.found_visible;
    usable[i] = 1;
    err_px.push_back(std::hypot(track[i].u - truth[i].u, track[i].v - truth[i].v));
    to_mill(track[i].u, track[i].v, tx[i], ty[i]);
    err_mm.push_back(1e3 * std::hypot(tx[i] - truth[i].x, ty[i] - truth[i].y));
  }
  res.detection_rate = res.visible_frames > 0 ? static_cast<double>(res.found_visible) / res.visible_frames : 0;
  res.rmse_px = rms(err_px);
  res.p95_px = percentile95(err_px);
  res.max_px = err_px.empty() ? 0 : *std::max_element(err_px.begin(), err_px.end());
  res.rmse_mm = rms(err_mm);
  res.p95_mm = percentile95(err_mm);

  // E_k from consecutive usable frames (Eq. 3.1: forward difference over one
  // camera interval), E_p at every usable frame (Eq. 3.5, y0 = -R); the true
  // series at exactly the same frames.
  std::vector<double> ek_tr, ek_true, ep_tr, ep_true;
  const double y0 = -run.mill_radius;
  for (int i = 0; i < n; ++i) {
    if (!usable[i]) continue;
    ep_tr.push_back(body_mass * kG * (ty[i] - y0));
    ep_true.push_back(body_mass * kG * (truth[i].y - y0));
    if (i + 1 < n && usable[i + 1]) {
      const double tau = rig.times()[i + 1] - rig.times()[i];
      ek_tr.push_back(0.5 * body_mass * (std::pow(tx[i + 1] - tx[i], 2) + std::pow(ty[i + 1] - ty[i], 2)) / (tau * tau));
      ek_true.push_back(0.5 * body_mass *
                        (std::pow(truth[i + 1].x - truth[i].x, 2) + std::pow(truth[i + 1].y - truth[i].y, 2)) / (tau * tau));
    }
  }
  res.E_k = moments(ek_tr, ek_true);
  res.E_p = moments(ep_tr, ep_true);

  if (!opt.annotate_dir.empty()) {
    fs::create_directories(opt.annotate_dir);
    if (worst_frame >= 0) keep[worst_frame] = worst_img;
    for (auto& [i, img] : keep) {
      const bool have = track[i].status == tracker::Status::found;
      annotate(img, truth[i].u, truth[i].v, have, track[i].u, track[i].v);
      char name[64];
      std::snprintf(name, sizeof name, "annotated_%05d%s.png", i, i == worst_frame ? "_worst" : "");
      const std::string path = (fs::path(opt.annotate_dir) / name).string();
      tracker::write_png(img, path);
      res.annotated.push_back(path);
    }
  }
  return res;
}

}  // namespace millsim::render
