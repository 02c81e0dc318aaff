#include "media/frame_source.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "media/png_io.hpp"

namespace fs = std::filesystem;

namespace millsim::tracker {

PngFolderSource::PngFolderSource(const std::string& folder, double fps) : fps_(fps) {
  if (!std::isfinite(fps) || fps <= 0) throw InputError(folder + ": fps must be a number > 0");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw InputError(folder + ": no such folder");
  for (const auto& e : fs::directory_iterator(folder)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png") files_.push_back(e.path().string());
  }
  if (files_.empty()) throw InputError(folder + ": no .png frames in the folder");
  // Plain byte order, not "natural" order: frame_10 before frame_9 would show up
  // as a jumping track, so the doc asks for zero-padded names instead.
  std::sort(files_.begin(), files_.end());
}

bool PngFolderSource::next(Image& img, double& t) {
  if (pos_ >= files_.size()) return false;
  img = read_png(files_[pos_]);
  t = static_cast<double>(pos_) / fps_;
  ++pos_;
  return true;
}

std::string PngFolderSource::frame_name() const { return pos_ == 0 ? std::string() : files_[pos_ - 1]; }

}  // namespace millsim::tracker
