#pragma once
// Encodes rendered frames into a video file through FFmpeg. The file is written
// as PATH.part and renamed to PATH by close(), so an interrupted render leaves
// no half-written video (and an older PATH stays as it was). docs/rendering.md,
// "Video".
#include <memory>
#include <string>

#include "media/image.hpp"

namespace millsim::render {

struct VideoOptions {
  // Constant-rate-factor quality for encoders that have one (x264: 0 lossless
  // in luma, 18 visually lossless, 23 x264's default, 51 worst). Encoders
  // without it (MPEG-4 part 2) use a fixed quantiser of 2, their finest.
  double crf = 18;
  // Encoder name (ffmpeg -encoders), e.g. "libx264", "mpeg4"; empty: by extension.
  std::string codec;
  // Encoder threads; 0 lets the encoder choose. With one thread x264 and
  // MPEG-4 are deterministic: the same frames give the same bytes.
  int threads = 1;
};

class VideoWriter {
 public:
  // The container comes from the extension of `path`: .mp4 and .mkv get
  // H.264 (libx264; MPEG-4 part 2 when libx264 is missing, said once on
  // stderr), .avi MPEG-4 part 2. Pixels are yuv420p, so width and height must
  // be even. fps > 0, any value (29.97 is stored as the fraction 2997/100).
  // Throws InputError "PATH: what" on any of these, or when PATH.part cannot
  // be created.
  VideoWriter(const std::string& path, int width, int height, double fps, VideoOptions opt = {});
  // Without close() the partial file is removed.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends one frame, shown at t = frames so far / fps. It must have the
  // writer's width and height (std::invalid_argument otherwise).
  void write(const tracker::Image& img);
  // Flushes the encoder, writes the container's index and renames PATH.part
  // to PATH. A second call does nothing; write() after it throws std::logic_error.
  void close();

  const std::string& encoder() const;  // the encoder used, e.g. "libx264"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim::render
