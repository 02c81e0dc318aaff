#pragma once
// Where frames come from, kept behind one small interface so the tracker does
// not care whether it reads a PNG folder now or a video through FFmpeg later.
#include <string>
#include <vector>

#include "media/image.hpp"

namespace millsim::tracker {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills the next frame and its time in s; false once there are no more.
  virtual bool next(Image& img, double& t) = 0;
  // Names the last frame returned by next(), for error messages.
  virtual std::string frame_name() const = 0;
};

// The folder's *.png files (extension matched case-insensitively, other files
// ignored), sorted by name, so zero-padded numbering (frame_0001.png) gives
// time order; frame i is at t = i / fps. Throws InputError when the folder is
// missing or holds no PNG, or fps is not a finite number > 0.
class PngFolderSource : public FrameSource {
 public:
  PngFolderSource(const std::string& folder, double fps);
  bool next(Image& img, double& t) override;
  std::string frame_name() const override;
  std::size_t size() const { return files_.size(); }
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::vector<std::string> files_;
  double fps_;
  std::size_t pos_ = 0;
};

}  // namespace millsim::tracker
