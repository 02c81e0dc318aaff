#pragma once
// Frames of a video file through FFmpeg: any container and codec libavformat and
// libavcodec know (MP4, AVI, MKV, MOV, ...). docs/tracker.md, "Video".
#include <memory>
#include <optional>
#include <string>

#include "media/frame_source.hpp"

namespace millsim::tracker {

// Decodes the file's best video stream to 8-bit RGB (colour matrix and range
// from the stream's tags, BT.601 limited range when untagged). Frame i is at
// t = its presentation time minus the stream's start time; with `fps` given,
// or for a frame without a timestamp, at t = i / fps. The constructor decodes
// the first frame, so a file that is missing, empty, not a video, has no video
// stream or no decodable frame throws InputError "FILE: what" at once.
class VideoSource : public FrameSource {
 public:
  explicit VideoSource(const std::string& path, std::optional<double> fps = std::nullopt);
  ~VideoSource() override;
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  bool next(Image& img, double& t) override;
  // "clip.mp4 frame 17": the path as given, the 0-based index of the last frame returned.
  std::string frame_name() const override;

  // `fps` when given, else the stream's average frame rate (0 when the
  // container has none).
  double fps() const;
  // Of the first frame.
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim::tracker
