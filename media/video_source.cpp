#include "media/video_source.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "media/libav.hpp"

extern "C" {
#include <libavutil/pixdesc.h>
}

namespace fs = std::filesystem;

namespace millsim::tracker {

struct VideoSource::Impl {
  std::string path;
  std::optional<double> fps_given;
  double fps = 0;
  libav::InputFormat fmt;
  AVStream* stream = nullptr;
  libav::Codec dec;
  libav::Packet pkt{av_packet_alloc()};
  libav::Frame frame{av_frame_alloc()};
  libav::Sws sws;
  libav::Frame rgb;
  int width = 0, height = 0;  // of the first frame
  bool pending = false;       // `frame` holds a decoded frame next() has not returned yet
  long long index = -1;       // of the last frame next() returned

  std::string next_name() const { return path + " frame " + std::to_string(index + 1); }

  // The next frame of the stream into `frame`; false at the end.
  bool decode() {
    for (;;) {
      const int r = avcodec_receive_frame(dec.get(), frame.get());
      if (r == 0) return true;
      if (r == AVERROR_EOF) return false;
      if (r != AVERROR(EAGAIN)) throw InputError(next_name() + ": cannot decode (" + libav::error_text(r) + ")");
      const int rd = av_read_frame(fmt.get(), pkt.get());
      if (rd == AVERROR_EOF) {
        avcodec_send_packet(dec.get(), nullptr);  // drain: the decoder still holds the last frames
        continue;
      }
      if (rd < 0) throw InputError(next_name() + ": cannot read (" + libav::error_text(rd) + ")");
      if (pkt->stream_index == stream->index) {
        const int s = avcodec_send_packet(dec.get(), pkt.get());
        // A damaged packet costs its own frames, not the rest of the video (as in the ffmpeg tool).
        if (s < 0 && s != AVERROR_INVALIDDATA) {
          av_packet_unref(pkt.get());
          throw InputError(next_name() + ": cannot decode (" + libav::error_text(s) + ")");
        }
      }
      av_packet_unref(pkt.get());
    }
  }

  double time_of(const AVFrame& f) const {
    if (fps_given) return index / *fps_given;
    if (f.best_effort_timestamp == AV_NOPTS_VALUE) {
      if (fps <= 0) throw InputError(path + " frame " + std::to_string(index) + ": no timestamp and no frame rate in the file");
      return index / fps;
    }
    const std::int64_t start = stream->start_time == AV_NOPTS_VALUE ? 0 : stream->start_time;
    return static_cast<double>(f.best_effort_timestamp - start) * stream->time_base.num / stream->time_base.den;
  }

  void convert(const AVFrame& f, Image& img) {
    const auto src = static_cast<AVPixelFormat>(f.format);
    // Interpolated chroma and exact rounding rather than swscale's fast path:
    // 0.12 instead of 0.14 levels mean error in the MP4 round trip (test_video).
    sws.reset(sws_getCachedContext(sws.release(), f.width, f.height, src, f.width, f.height, AV_PIX_FMT_RGB24,
                                   SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr));
    if (!sws) throw InputError(path + " frame " + std::to_string(index) + ": cannot convert " + av_get_pix_fmt_name(src) + " to RGB");
    // The stream's own matrix and range; swscale's guess (BT.601, limited
    // range unless a yuvj format) stays where the stream leaves them unset.
    int *inv_table, *table, src_full, dst_full, brightness, contrast, saturation;
    sws_getColorspaceDetails(sws.get(), &inv_table, &src_full, &table, &dst_full, &brightness, &contrast, &saturation);
    if (f.color_range != AVCOL_RANGE_UNSPECIFIED) src_full = f.color_range == AVCOL_RANGE_JPEG;
    sws_setColorspaceDetails(sws.get(), sws_getCoefficients(f.colorspace), src_full, table, 1, brightness, contrast, saturation);
    if (!rgb || rgb->width != f.width || rgb->height != f.height) rgb = libav::alloc_frame(AV_PIX_FMT_RGB24, f.width, f.height);
    sws_scale(sws.get(), f.data, f.linesize, 0, f.height, rgb->data, rgb->linesize);
    img = Image(f.width, f.height);
    const std::size_t row = 3 * static_cast<std::size_t>(f.width);
    for (int y = 0; y < f.height; ++y) std::memcpy(img.at(0, y), rgb->data[0] + static_cast<std::size_t>(y) * rgb->linesize[0], row);
  }
};

VideoSource::VideoSource(const std::string& path, std::optional<double> fps) : impl_(std::make_unique<Impl>()) {
  libav::silence_log();
  Impl& m = *impl_;
  m.path = path;
  m.fps_given = fps;
  if (fps && !(std::isfinite(*fps) && *fps > 0)) throw InputError(path + ": fps must be a number > 0");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0) throw InputError(path + ": empty file (0 bytes), not a video");
  if (!m.pkt || !m.frame) throw std::bad_alloc();

  AVFormatContext* raw = nullptr;
  // "file:" so that a name with a colon is never taken for a protocol (http:, pipe:, ...).
  int r = avformat_open_input(&raw, ("file:" + path).c_str(), nullptr, nullptr);
  if (r < 0) throw InputError(path + ": not a video file FFmpeg can read (" + libav::error_text(r) + ")");
  m.fmt.reset(raw);
  r = avformat_find_stream_info(raw, nullptr);
  if (r < 0) throw InputError(path + ": cannot read its streams (" + libav::error_text(r) + ")");
  const int idx = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (idx < 0) throw InputError(path + ": no video stream");
  m.stream = raw->streams[idx];
  for (unsigned i = 0; i < raw->nb_streams; ++i)
    if (static_cast<int>(i) != idx) raw->streams[i]->discard = AVDISCARD_ALL;
  const AVCodec* codec = avcodec_find_decoder(m.stream->codecpar->codec_id);
  if (!codec) throw InputError(path + ": no decoder for its video codec " + avcodec_get_name(m.stream->codecpar->codec_id));
  m.dec.reset(avcodec_alloc_context3(codec));
  if (!m.dec) throw std::bad_alloc();
  r = avcodec_parameters_to_context(m.dec.get(), m.stream->codecpar);
  if (r < 0) throw InputError(path + ": bad video stream parameters (" + libav::error_text(r) + ")");
  m.dec->pkt_timebase = m.stream->time_base;
  m.dec->thread_count = 0;  // decoding is exact whatever the thread count, so take them all
  r = avcodec_open2(m.dec.get(), codec, nullptr);
  if (r < 0) throw InputError(path + ": cannot open the " + codec->name + " decoder (" + libav::error_text(r) + ")");

  const AVRational rate = av_guess_frame_rate(raw, m.stream, nullptr);
  m.fps = fps ? *fps : rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0;
  if (!m.decode()) throw InputError(path + ": no video frame could be decoded");
  m.pending = true;
  m.width = m.frame->width;
  m.height = m.frame->height;
}

VideoSource::~VideoSource() = default;

bool VideoSource::next(Image& img, double& t) {
  Impl& m = *impl_;
  if (!m.pending && !m.decode()) return false;
  m.pending = false;
  ++m.index;
  m.convert(*m.frame, img);
  t = m.time_of(*m.frame);
  return true;
}

std::string VideoSource::frame_name() const {
  return impl_->index < 0 ? std::string() : impl_->path + " frame " + std::to_string(impl_->index);
}

double VideoSource::fps() const { return impl_->fps; }
int VideoSource::width() const { return impl_->width; }
int VideoSource::height() const { return impl_->height; }

}  // namespace millsim::tracker
