// millsim track FRAMES --out track.csv [--config tracker.toml]
// [--corrections FILE] [--fps HZ] [--rim-calibration R_M]: follows the colour marker through a folder of
// PNG frames or a video file (docs/tracker.md) and writes a lab-format track.csv.
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "output_path.hpp"
#include "core/error.hpp"
#include "media/open_frame_source.hpp"
#include "tracker/colour_tracker.hpp"
#include "tracker/rim_calibration.hpp"
#include "tracker/track_writer.hpp"

namespace millsim::apps {

void add_track_command(CLI::App& app) {
  struct Args {
    std::string frames, out, config, corrections;
    std::optional<double> fps, rim;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("track", "Track a colour marker through a folder of PNG frames or a video");
  cmd->add_option("frames", a->frames, "Folder of PNG frames (in name order) or a video file (MP4, AVI, MKV, ...)")
      ->required();
  cmd->add_option("--out", a->out, "Track file to write (lab format; a _status.csv sidecar goes beside it)")
      ->required();
  cmd->add_option("--config", a->config, "Tracker config (TOML, docs/tracker.md); default: built-in");
  cmd->add_option("--corrections", a->corrections, "Hand corrections, CSV frame,x_px,y_px");
  cmd->add_option("--fps", a->fps,
                  "Frame rate in Hz, t = frame / fps (default: 30 for a folder, the file's timestamps for a video)");
  cmd->add_option("--rim-calibration", a->rim,
                  "Calibrate from the mill rim in the first frame, whose radius is this (m, e.g. 0.762); "
                  "replaces the config's calibration")
      ->check(CLI::PositiveNumber);
  cmd->callback([a] {
    using namespace tracker;
    // The status sidecar is written beside the track, so both must spare the inputs.
    check_output_path("--out", a->out, {a->frames, a->config, a->corrections});
    TrackerConfig cfg = a->config.empty() ? TrackerConfig{} : read_tracker_config(a->config);
    std::map<int, int> corr_line;
    const Corrections corr = a->corrections.empty() ? Corrections{} : read_corrections(a->corrections, &corr_line);
    const std::unique_ptr<FrameSource> src = open_frame_source(a->frames, a->fps);
    // The loop of track(), so that a correction beyond the last frame (a video's
    // frame count is known only once it is read) is reported against its file.
    ColourTracker tracker(cfg, corr);
    std::vector<FrameResult> r;
    Image img;
    double t = 0;
    bool first = true;
    while (src->next(img, t)) {
      // Only now is the frame size known; refuse before anything is printed or written.
      if (first) check_corrections_in_frame(corr, corr_line, a->corrections, img.width, img.height);
      if (first && a->rim) {
        RimFit fit;
        try {
          fit = fit_rim(img);
        } catch (const InputError& e) {
          throw InputError(src->frame_name() + ": " + e.what());
        }
        cfg.calibration = rim_calibration(fit, *a->rim);
        tracker = ColourTracker(cfg, corr);
        std::printf("millsim track: rim in %s: centre (%.2f, %.2f) px, radius %.2f px (%d edge points, rms %.2f px): "
                    "%.4f mm/px\n",
                    src->frame_name().c_str(), fit.u0, fit.v0, fit.radius_px, fit.points, fit.rms_px,
                    1e3 * *a->rim / fit.radius_px);
      }
      first = false;
      r.push_back(tracker.process(img, t));
    }
    if (!corr.empty() && corr.rbegin()->first >= static_cast<int>(r.size()))
      throw InputError(a->corrections + ": frame " + std::to_string(corr.rbegin()->first) + " is beyond the last frame (" +
                       std::to_string(static_cast<int>(r.size()) - 1) + ") of " + a->frames);
    int n[4] = {0, 0, 0, 0}, edge = 0;
    for (const FrameResult& f : r) ++n[static_cast<int>(f.status)], edge += f.at_edge;
    // A track with no position is almost always the wrong hue window or footage:
    // say so rather than write an empty track for the importer to trip over.
    if (n[static_cast<int>(Status::found)] + n[static_cast<int>(Status::corrected)] == 0) {
      char hue[64];
      std::snprintf(hue, sizeof hue, "[%g, %g]", cfg.hue_min, cfg.hue_max);
      throw InputError(a->frames + ": no marker found in any of its " + std::to_string(r.size()) +
                       " frames (hue window " + hue + " deg" +
                       (n[static_cast<int>(Status::ambiguous)] ? ", " + std::to_string(n[2]) + " ambiguous" : "") +
                       "); check the tracker config");
    }
    write_track(r, cfg.calibration, a->out);
    std::printf("millsim track: %s: %zu frames: %d found (%d at the image edge), %d lost, %d ambiguous, %d corrected -> %s\n",
                a->frames.c_str(), r.size(), n[0], edge, n[1], n[2], n[3], a->out.c_str());
    const auto& c = cfg.calibration;
    if (c[0][0] == 1 && c[0][1] == 0 && c[0][2] == 0 && c[1][0] == 0 && c[1][1] == 1 && c[1][2] == 0)
      std::printf("millsim track: note: no calibration in the config, so x, y are pixels, not metres\n");
  });
}

}  // namespace millsim::apps
