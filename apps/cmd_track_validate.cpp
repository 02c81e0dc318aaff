// millsim track-validate RUN.h5 [--degrade LIST] [--json OUT] [--annotate DIR] [--body NAME]
// [--size WxH] [--fps N] [--from S --to S] [--video FILE]: renders the run, encodes it, tracks
// the marker in the decoded video and compares with the ground truth (docs/tracker.md).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_path.hpp"
#include "core/error.hpp"
#include "io/h5file.hpp"
#include "measure/json_file.hpp"
#include "render/track_validation.hpp"

namespace millsim::apps {

void add_track_validate_command(CLI::App& app) {
  struct Args {
    std::string run, degrade, json, annotate, body, video, size = "640x480";
    double from = -1e300, to = 1e300, fps = 30;
    bool rim = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("track-validate", "Render, encode and track a run; compare the track with the ground truth");
  cmd->add_option("run", a->run, "Run file (HDF5) written by millsim run")->required();
  cmd->add_option("--degrade", a->degrade, "Lab-camera degradations, as for millsim render");
  cmd->add_option("--json", a->json, "Write the results as JSON");
  cmd->add_option("--annotate", a->annotate, "Folder for a few frames with the true (green) and tracked (red) centres");
  cmd->add_option("--body", a->body, "Instrumented body to track (default: the first)");
  cmd->add_option("--video", a->video, "Keep the rendered video here (default: a temporary file)");
  cmd->add_option("--size", a->size, "Image size WxH in px (default: the scene's [camera])");
  cmd->add_option("--fps", a->fps, "Camera rate, frames/s (default: the scene's [camera])");
  cmd->add_option("--from", a->from, "First frame time, s");
  cmd->add_option("--to", a->to, "Last frame time, s");
  cmd->add_flag("--rim-calibration", a->rim,
                "Calibrate from the mill rim in the first frame (the lab's way) instead of the camera's pinhole");
  cmd->callback([a, cmd] {
    using namespace render;
    if (!a->json.empty()) check_output_path("--json", a->json, {a->run, a->video});
    if (!a->video.empty()) check_output_path("--video", a->video, {a->run, a->json});
    const RunData run = read_run(a->run);
    ValidationOptions o;
    o.rig = rig_options(run);  // the run's [camera], then the command line
    char tail = 0;
    if (cmd->count("--size") && std::sscanf(a->size.c_str(), "%dx%d%c", &o.rig.width, &o.rig.height, &tail) != 2)
      throw InputError("--size " + a->size + ": expected WxH, e.g. 640x480");
    if (cmd->count("--fps")) o.rig.fps = a->fps;
    o.rig.from = a->from;
    o.rig.to = a->to;
    o.rig.degrade = parse_degradations(a->degrade);
    o.body = a->body;
    o.video = a->video;
    o.annotate_dir = a->annotate;
    o.rim_calibration = a->rim;
    double mass = 0;
    {
      io::H5Reader h(a->run);
      if (!h.has("/bodies/mass")) throw InputError(a->run + ": no /bodies/mass");
      const auto m = h.read("/bodies/mass");
      for (std::size_t i = 0; i < run.bodies(); ++i)
        if (run.instrumented[i] != 0 && (a->body.empty() || run.names[i] == a->body)) {
          mass = m.at(i);
          break;
        }
    }
    std::fprintf(stderr, "track-validate: rendering, encoding and tracking %s\n", a->run.c_str());
    const ValidationResult r = validate_tracking(run, mass, o);
    nlohmann::json j;
    j["run"] = a->run;
    j["body"] = r.body;
    j["degrade"] = a->degrade.empty() ? "none" : a->degrade;
    j["size"] = std::to_string(o.rig.width) + "x" + std::to_string(o.rig.height);
    j["fps"] = o.rig.fps;
    j["encoder"] = r.encoder;
    j["frames"] = r.frames;
    j["visible_frames"] = r.visible_frames;
    j["found_visible"] = r.found_visible;
    j["found_hidden"] = r.found_hidden;
    j["ambiguous"] = r.ambiguous;
    j["detection_rate"] = r.detection_rate;
    j["rmse_px"] = r.rmse_px;
    j["p95_px"] = r.p95_px;
    j["max_px"] = r.max_px;
    j["rmse_mm"] = r.rmse_mm;
    j["p95_mm"] = r.p95_mm;
    j["calibration"] = a->rim ? "rim" : "pinhole";
    j["calibration_plane_z_m"] = r.calibration_plane_z;
    if (a->rim) j["rim_fit"] = {{"u0_px", r.rim_u0}, {"v0_px", r.rim_v0}, {"radius_px", r.rim_radius_px}, {"rms_px", r.rim_rms_px}};
    for (const auto& [name, m] : {std::pair{"E_k", r.E_k}, std::pair{"E_p", r.E_p}})
      j[name] = {{"tracked_mean_J", m.tracked_mean}, {"tracked_std_J", m.tracked_std}, {"true_mean_J", m.true_mean},
                 {"true_std_J", m.true_std}, {"mean_rel_diff", m.mean_rel_diff}, {"samples", m.samples}};
    j["render_frames_per_s"] = r.render_fps;
    j["decode_and_track_frames_per_s"] = r.decode_track_fps;
    j["track_frames_per_s"] = r.track_fps;
    j["annotated"] = r.annotated;
    if (!a->json.empty()) measure::write_json(a->json, j);
    std::printf("millsim track-validate: %s, body %s: %d frames, %d visible; detection %.2f %%, RMSE %.3f px "
                "(%.2f mm), p95 %.3f px; E_k mean %+.2f %%, E_p mean %+.2f %% (tracked vs true)%s%s\n",
                a->run.c_str(), r.body.c_str(), r.frames, r.visible_frames, 100 * r.detection_rate, r.rmse_px, r.rmse_mm,
                r.p95_px, 100 * r.E_k.mean_rel_diff, 100 * r.E_p.mean_rel_diff, a->json.empty() ? "" : " -> ",
                a->json.c_str());
  });
}

}  // namespace millsim::apps
