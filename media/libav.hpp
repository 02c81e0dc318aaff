#pragma once
// Owning handles for the FFmpeg (libav*) C structs the video reader and writer
// use, and the one-line text of a libav error code.
#include <memory>
#include <new>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

namespace millsim::libav {

struct InputFormatDeleter {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct OutputFormatDeleter {
  void operator()(AVFormatContext* c) const {
    if (c->pb && !(c->oformat->flags & AVFMT_NOFILE)) avio_closep(&c->pb);
    avformat_free_context(c);
  }
};
struct CodecDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
  void operator()(SwsContext* c) const { sws_freeContext(c); }
};

using InputFormat = std::unique_ptr<AVFormatContext, InputFormatDeleter>;
using OutputFormat = std::unique_ptr<AVFormatContext, OutputFormatDeleter>;
using Codec = std::unique_ptr<AVCodecContext, CodecDeleter>;
using Frame = std::unique_ptr<AVFrame, FrameDeleter>;
using Packet = std::unique_ptr<AVPacket, PacketDeleter>;
using Sws = std::unique_ptr<SwsContext, SwsDeleter>;

inline std::string error_text(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

// libav logs its own diagnostics to stderr; every failure already reaches the
// user as one exception message naming the file, so its log would only add
// stray lines (x264's statistics, "moov atom not found", ...).
inline void silence_log() {
  static const bool once = (av_log_set_level(AV_LOG_QUIET), true);
  (void)once;
}

// A frame of the given format and size with libav's padded, aligned buffers:
// swscale's SIMD paths may read or write a little past the end of a row, so
// they are never pointed at a tightly packed tracker::Image directly.
inline Frame alloc_frame(AVPixelFormat fmt, int width, int height) {
  Frame f(av_frame_alloc());
  if (!f) throw std::bad_alloc();
  f->format = fmt;
  f->width = width;
  f->height = height;
  if (av_frame_get_buffer(f.get(), 0) < 0) throw std::bad_alloc();
  return f;
}

}  // namespace millsim::libav
