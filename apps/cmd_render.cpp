// millsim render RUN.h5 [--out VIDEO.mp4] [--frames DIR] [--size WxH] [--fps N] [--from S --to S]
// [--degrade LIST] [--distance M] [--supersample K] [--no-shadows]: draws the run as the lab
// camera sees it (OSMesa, docs/rendering.md), at the camera rate, into an H.264 video and/or a
// PNG folder, with the markers' ground truth, the camera intrinsics and a tracker calibration
// beside it.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"
#include "media/png_io.hpp"
#include "media/video_writer.hpp"
#include "output_path.hpp"
#include "progress.hpp"
#include "render/atomic_file.hpp"
#include "render/camera_rig.hpp"

namespace fs = std::filesystem;

namespace millsim::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_render_signal(int) { g_stop.store(true); }

// Sidecar names: DIR/ground_truth.csv for a folder, clip.truth.csv beside clip.mp4.
std::string sidecar(const std::string& video, const std::string& frames, const std::string& folder_name,
                    const std::string& suffix) {
  if (!frames.empty()) return (fs::path(frames) / folder_name).string();
  fs::path p(video);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

}  // namespace

void add_render_command(CLI::App& app) {
  struct Args {
    std::string run, out, frames, size = "640x480", degrade;
    double from = -1e300, to = 1e300, distance = 1.5, fps = 30;
    int supersample = 1;
    bool no_shadows = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("render", "Render a run as the lab camera sees it: video and/or PNG frames, with ground truth");
  cmd->add_option("run", a->run, "Run file (HDF5) written by millsim run")->required();
  cmd->add_option("--out", a->out, "Video file to write (.mp4: H.264; .mkv, .avi)");
  cmd->add_option("--frames", a->frames, "Folder to write frame_NNNNN.png, ground_truth.csv, camera.csv, tracker.toml");
  cmd->add_option("--size", a->size, "Image size WxH in px (default: the scene's [camera])");
  cmd->add_option("--fps", a->fps, "Camera rate, frames/s (default: the scene's [camera])");
  cmd->add_option("--from", a->from, "First frame time, s (default: the run's first sample)");
  cmd->add_option("--to", a->to, "Last frame time, s (default: the run's last sample)");
  cmd->add_option("--degrade", a->degrade, "Lab-camera degradations: blur[=S],exposure[=G],white[=R:G:B],noise[=SIGMA],compress[=CRF]");
  cmd->add_option("--distance", a->distance, "Camera distance in front of the mill's front face, m (default: the scene's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--supersample", a->supersample, "Anti-aliasing: k x k samples a pixel (default: the scene's)")
      ->check(CLI::Range(1, 8));
  cmd->add_flag("--no-shadows", a->no_shadows, "Skip the shadow map (faster)");
  cmd->callback([a, cmd] {
    using namespace render;
    if (a->out.empty() && a->frames.empty()) throw InputError("render: give --out VIDEO and/or --frames DIR");
    if (cmd->count("--out")) check_output_path("--out", a->out, {a->run});
    if (cmd->count("--frames")) check_output_path("--frames", a->frames, {a->run}, OutputKind::Folder);
    // Stop between frames so the video's and the folder's .part files are removed, as run does.
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(sig, on_render_signal);
    const RunData run = read_run(a->run);
    // The run's [camera], then what the command line gives.
    RigOptions o = rig_options(run);
    char tail = 0;
    if (cmd->count("--size") && std::sscanf(a->size.c_str(), "%dx%d%c", &o.width, &o.height, &tail) != 2)
      throw InputError("--size " + a->size + ": expected WxH, e.g. 640x480");
    if (cmd->count("--fps")) o.fps = a->fps;
    if (cmd->count("--distance")) o.distance = a->distance;
    if (cmd->count("--supersample")) o.render.supersample = a->supersample;
    if (a->no_shadows) o.render.shadows = false;
    o.from = a->from;
    o.to = a->to;
    o.degrade = parse_degradations(a->degrade);
    CameraRig rig(run, o);
    const std::size_t n = rig.times().size();

    // Frames go to DIR.part and the folder is renamed when complete; an older
    // render's folder is replaced, anything else is refused.
    const std::string part_dir = a->frames.empty() ? std::string() : a->frames + ".part";
    if (!a->frames.empty()) {
      if (fs::exists(a->frames) && !fs::exists(fs::path(a->frames) / "ground_truth.csv") && !fs::is_empty(a->frames))
        throw InputError(a->frames + ": exists and is not a millsim render folder (no ground_truth.csv); not replacing it");
      fs::remove_all(part_dir);
      fs::create_directories(part_dir);
    }
    std::optional<VideoWriter> video;
    if (!a->out.empty()) {
      VideoOptions vo;
      vo.crf = o.degrade.crf;
      video.emplace(a->out, o.width, o.height, o.fps, vo);
    }
    std::string truth = "frame,t,u_px,v_px,x_m,y_m,z_m,visible,visible_share,marker\n";
    CountProgress progress("render", static_cast<double>(n), "frames");
    double render_s = 0;
    char line[256];
    for (std::size_t i = 0; i < n; ++i) {
      if (g_stop.load()) {
        video.reset();  // without close() the writer removes its .part file
        if (!part_dir.empty()) fs::remove_all(part_dir);
        progress.done();
        std::fprintf(stderr, "millsim render: interrupted at frame %zu of %zu; no output written\n", i, n);
        throw CLI::RuntimeError(130);
      }
      const auto r0 = std::chrono::steady_clock::now();
      const RigFrame f = rig.frame(static_cast<int>(i));
      render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      if (video) video->write(f.image);
      if (!part_dir.empty()) {
        std::snprintf(line, sizeof line, "frame_%05zu.png", i);
        tracker::write_png(f.image, (fs::path(part_dir) / line).string());
      }
      for (const MarkerTruth& g : f.truth) {
        std::snprintf(line, sizeof line, "%zu,%.6f,%.4f,%.4f,%.6f,%.6f,%.6f,%d,%.3f,%s\n", i, f.t, g.u, g.v, g.x, g.y,
                      g.z, g.visible ? 1 : 0, g.visible_share, g.name.c_str());
        truth += line;
      }
      progress.update(static_cast<double>(i + 1), f.t);
    }
    progress.done();
    const double z0 = rig.marker_plane();
    if (video) video->close();
    const std::string dir = part_dir.empty() ? std::string() : part_dir;
    auto write_sidecars = [&](const std::string& base_frames) {
      write_text_atomic(sidecar(a->out, base_frames, "ground_truth.csv", ".truth.csv"), truth);
      write_camera_csv(rig.camera(), sidecar(a->out, base_frames, "camera.csv", ".camera.csv"));
      write_tracker_toml(rig.calibration(z0), z0, marker_hue_window(MarkerColour::blue),
                         sidecar(a->out, base_frames, "tracker.toml", ".tracker.toml"));
    };
    if (!a->out.empty()) write_sidecars("");
    if (!dir.empty()) {
      write_sidecars(dir);
      fs::remove_all(a->frames);
      fs::rename(dir, a->frames);
    }
    std::printf("millsim render: %s: %zu frames %dx%d at %g frames/s -> %s%s%s; drawing alone %.1f frames/s\n",
                a->run.c_str(), n, o.width, o.height, o.fps, a->out.empty() ? "" : a->out.c_str(),
                !a->out.empty() && !a->frames.empty() ? " and " : "", a->frames.c_str(), n / render_s);
  });
}

}  // namespace millsim::apps
