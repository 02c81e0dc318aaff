#include "media/open_frame_source.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "media/video_source.hpp"

namespace millsim::tracker {

std::unique_ptr<FrameSource> open_frame_source(const std::string& path, std::optional<double> fps) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file or folder");
  if (std::filesystem::is_directory(path, ec)) return std::make_unique<PngFolderSource>(path, fps.value_or(30));
  return std::make_unique<VideoSource>(path, fps);
}

}  // namespace millsim::tracker
