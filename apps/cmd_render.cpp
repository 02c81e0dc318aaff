// millsim render RUN.h5 --frames DIR [--size WxH] [--from S --to S] [--every N]
// [--distance M] [--supersample K] [--no-shadows]: draws the run's output samples off-screen
// (OSMesa) as DIR/frame_00000.png ... and writes the markers' ground truth to
// DIR/ground_truth.csv (docs/rendering.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "render/frame_scene.hpp"
#include "render/ground_truth.hpp"
#include "render/osmesa_renderer.hpp"
#include "tracker/png_io.hpp"

namespace millsim::apps {

void add_render_command(CLI::App& app) {
  struct Args {
    std::string run, frames, size = "640x480";
    double from = -1e300, to = 1e300, distance = 1.5;
    int every = 1, supersample = 1;
    bool no_shadows = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("render", "Render a run's frames off-screen (PNG) with the markers' ground truth");
  cmd->add_option("run", a->run, "Run file (HDF5) written by millsim run")->required();
  cmd->add_option("--frames", a->frames, "Folder to write frame_NNNNN.png and ground_truth.csv into")->required();
  cmd->add_option("--size", a->size, "Image size WxH in px")->capture_default_str();
  cmd->add_option("--from", a->from, "First time to draw, s (default: the first sample)");
  cmd->add_option("--to", a->to, "Last time to draw, s (default: the last sample)");
  cmd->add_option("--every", a->every, "Draw every N-th output sample")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--distance", a->distance, "Camera distance in front of the mill's front face, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--supersample", a->supersample, "Anti-aliasing: k x k samples a pixel")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  cmd->add_flag("--no-shadows", a->no_shadows, "Skip the shadow map (faster)");
  cmd->callback([a] {
    using namespace render;
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(a->size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
      throw InputError("--size " + a->size + ": expected WxH, e.g. 640x480 (16 to 8192 px)");
    const RunData run = read_run(a->run);
    double frame_r = run.mill_radius;
    for (const MillPart& p : run.parts)
      if (p.mesh && p.kind == PartKind::shell)
        for (const Vec3& v : p.mesh->vertices) frame_r = std::max(frame_r, std::hypot(v.x(), v.y()));
    const PinholeCamera cam =
        camera_from_hfov(w, h, framing_hfov(w, h, frame_r, a->distance), a->distance, run.mill_length);
    {
      const std::string cam_path = (std::filesystem::path(a->frames) / "camera.csv").string();
      std::filesystem::create_directories(a->frames);
      std::FILE* f = std::fopen(cam_path.c_str(), "w");
      if (!f) throw InputError(cam_path + ": cannot write");
      std::fprintf(f, "width,height,fx_px,fy_px,cx_px,cy_px,camera_z_m,hfov_deg\n%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                   cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy, cam.position.z(),
                   2 * std::atan(0.5 * cam.width / cam.fx) * 180 / M_PI);
      std::fclose(f);
    }
    std::vector<std::size_t> samples;
    for (std::size_t s = 0; s < run.samples(); ++s)
      if (run.time[s] >= a->from - 1e-9 && run.time[s] <= a->to + 1e-9) samples.push_back(s);
    std::vector<std::size_t> picked;
    for (std::size_t i = 0; i < samples.size(); i += static_cast<std::size_t>(a->every)) picked.push_back(samples[i]);
    if (picked.empty()) throw InputError(a->run + ": no output sample in the time range given");
    std::filesystem::create_directories(a->frames);
    const std::string csv_path = (std::filesystem::path(a->frames) / "ground_truth.csv").string();
    std::FILE* csv = std::fopen(csv_path.c_str(), "w");
    if (!csv) throw InputError(csv_path + ": cannot write");
    std::fprintf(csv, "frame,t,u_px,v_px,x_m,y_m,visible,marker\n");
    RenderOptions opt;
    opt.supersample = a->supersample;
    opt.shadows = !a->no_shadows;
    OsMesaRenderer renderer(w, h, opt);
    const bool tty = ::isatty(2);
    const auto t0 = std::chrono::steady_clock::now();
    double last = -1e9, render_s = 0;
    for (std::size_t i = 0; i < picked.size(); ++i) {
      const auto r0 = std::chrono::steady_clock::now();
      const FrameScene scene = build_frame_scene(run, picked[i], cam);
      const tracker::Image img = renderer.render(scene);
      render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05zu.png", i);
      tracker::write_png(img, (std::filesystem::path(a->frames) / name).string());
      for (const MarkerTruth& g : ground_truth(scene))
        std::fprintf(csv, "%zu,%.6f,%.4f,%.4f,%.6f,%.6f,%d,%s\n", i, scene.t, g.u, g.v, g.x, g.y, g.visible ? 1 : 0,
                     g.name.c_str());
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (tty || wall - last >= 5 || i + 1 == picked.size()) {
        std::fprintf(stderr, "%srender: frame %zu/%zu, t = %.3f s, %.1f frames/s", tty ? "\r" : "", i + 1, picked.size(),
                     scene.t, (i + 1) / std::max(wall, 1e-9));
        if (!tty || i + 1 == picked.size()) std::fprintf(stderr, "\n");
        last = wall;
      }
    }
    if (std::fclose(csv) != 0) throw InputError(csv_path + ": write failed");
    std::printf("millsim render: %s: %zu frames %dx%d -> %s (ground truth: %s); drawing alone %.1f frames/s\n",
                a->run.c_str(), picked.size(), w, h, a->frames.c_str(), csv_path.c_str(), picked.size() / render_s);
  });
}

}  // namespace millsim::apps
