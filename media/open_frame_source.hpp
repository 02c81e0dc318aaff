#pragma once
// The one place that decides how a frames argument is read: a folder of PNGs
// or a video file.
#include <memory>
#include <optional>
#include <string>

#include "media/frame_source.hpp"

namespace millsim::tracker {

// A directory: PngFolderSource at `fps` (30 when not given). Anything else:
// VideoSource, timed by the file's timestamps, or by i / fps when given.
std::unique_ptr<FrameSource> open_frame_source(const std::string& path, std::optional<double> fps);

}  // namespace millsim::tracker
