// millsim track FRAMES_DIR --out track.csv [--config tracker.toml]
// [--corrections FILE] [--fps 30]: follows the colour marker through a folder of
// PNG frames (docs/tracker.md) and writes a lab-format track.csv.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "core/error.hpp"
#include "tracker/colour_tracker.hpp"
#include "tracker/frame_source.hpp"
#include "tracker/track_writer.hpp"

namespace millsim::apps {

void add_track_command(CLI::App& app) {
  struct Args {
    std::string frames, out, config, corrections;
    double fps = 30;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("track", "Track a colour marker through a folder of PNG frames");
  cmd->add_option("frames", a->frames, "Folder of PNG frames, in name order")->required();
  cmd->add_option("--out", a->out, "Track file to write (lab format; a _status.csv sidecar goes beside it)")
      ->required();
  cmd->add_option("--config", a->config, "Tracker config (TOML, docs/tracker.md); default: built-in");
  cmd->add_option("--corrections", a->corrections, "Hand corrections, CSV frame,x_px,y_px");
  cmd->add_option("--fps", a->fps, "Frame rate in Hz (t = frame / fps)")->capture_default_str();
  cmd->callback([a] {
    using namespace tracker;
    const TrackerConfig cfg = a->config.empty() ? TrackerConfig{} : read_tracker_config(a->config);
    const Corrections corr = a->corrections.empty() ? Corrections{} : read_corrections(a->corrections);
    PngFolderSource src(a->frames, a->fps);
    if (!corr.empty() && corr.rbegin()->first >= static_cast<int>(src.size()))
      throw InputError(a->corrections + ": frame " + std::to_string(corr.rbegin()->first) + " is beyond the last frame (" +
                       std::to_string(src.size() - 1) + ") of " + a->frames);
    const std::vector<FrameResult> r = track(src, cfg, corr);
    write_track(r, cfg.calibration, a->out);
    int n[4] = {0, 0, 0, 0}, edge = 0;
    for (const FrameResult& f : r) ++n[static_cast<int>(f.status)], edge += f.at_edge;
    std::printf("millsim track: %s: %zu frames: %d found (%d at the image edge), %d lost, %d ambiguous, %d corrected -> %s\n",
                a->frames.c_str(), r.size(), n[0], edge, n[1], n[2], n[3], a->out.c_str());
    const auto& c = cfg.calibration;
    if (c[0][0] == 1 && c[0][1] == 0 && c[0][2] == 0 && c[1][0] == 0 && c[1][1] == 1 && c[1][2] == 0)
      std::printf("millsim track: note: no calibration in the config, so x, y are pixels, not metres\n");
  });
}

}  // namespace millsim::apps
