#include "media/video_writer.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "media/libav.hpp"

extern "C" {
#include <libavutil/cpu.h>
#include <libavutil/opt.h>
}

namespace fs = std::filesystem;

namespace millsim::render {
namespace {

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

const AVCodec* choose_encoder(const std::string& path, const std::string& ext, const std::string& name) {
  if (!name.empty()) {
    const AVCodec* c = avcodec_find_encoder_by_name(name.c_str());
    if (!c || c->type != AVMEDIA_TYPE_VIDEO) throw InputError(path + ": no video encoder named " + name + " in this FFmpeg");
    return c;
  }
  // AVI has no presentation timestamps, which H.264's reordered frames need;
  // MPEG-4 part 2 without B-frames is what AVI players expect.
  if (ext != ".avi") {
    if (const AVCodec* c = avcodec_find_encoder_by_name("libx264")) return c;
    static std::atomic<bool> said{false};
    if (!said.exchange(true))
      std::fprintf(stderr, "millsim: note: this FFmpeg has no H.264 encoder (libx264); writing MPEG-4 part 2 instead\n");
  }
  const AVCodec* c = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (!c) throw InputError(path + ": this FFmpeg has no MPEG-4 encoder");
  return c;
}

bool takes_yuv420p(const AVCodec* c) {
  if (!c->pix_fmts) return true;  // the encoder does not say; avcodec_open2 will check
  for (const AVPixelFormat* p = c->pix_fmts; *p != AV_PIX_FMT_NONE; ++p)
    if (*p == AV_PIX_FMT_YUV420P) return true;
  return false;
}

}  // namespace

struct VideoWriter::Impl {
  std::string path, tmp, encoder;
  int width = 0, height = 0;
  libav::OutputFormat oc;
  AVStream* stream = nullptr;
  libav::Codec enc;
  libav::Frame rgb, yuv;
  libav::Packet pkt;
  libav::Sws sws;
  std::int64_t frames = 0;
  bool created = false;  // tmp exists on disk
  bool closed = false;   // tmp is renamed to path

  ~Impl() {
    oc.reset();  // closes tmp before it is removed
    std::error_code ec;
    if (created && !closed) fs::remove(tmp, ec);
  }

  void check(int r, const std::string& what) const {
    if (r < 0) throw InputError(path + ": " + what + " (" + libav::error_text(r) + ")");
  }

  // Feeds one frame (nullptr: the end) and writes every packet the encoder has ready.
  void send(const AVFrame* f) {
    check(avcodec_send_frame(enc.get(), f), "encoding failed");
    for (;;) {
      const int r = avcodec_receive_packet(enc.get(), pkt.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check(r, "encoding failed");
      av_packet_rescale_ts(pkt.get(), enc->time_base, stream->time_base);
      pkt->stream_index = stream->index;
      check(av_interleaved_write_frame(oc.get(), pkt.get()), "cannot write " + tmp);
    }
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps, VideoOptions opt)
    : impl_(std::make_unique<Impl>()) {
  libav::silence_log();
  Impl& m = *impl_;
  m.path = path;
  m.tmp = path + ".part";
  m.width = width;
  m.height = height;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  // Named explicitly: libav would otherwise guess the container from ".part".
  const std::string muxer = ext == ".mp4" ? "mp4" : ext == ".mkv" ? "matroska" : ext == ".avi" ? "avi" : "";
  if (muxer.empty()) throw InputError(path + ": unknown video extension '" + ext + "' (use .mp4, .mkv or .avi)");
  if (width <= 0 || height <= 0) throw InputError(path + ": frame size " + size_text(width, height) + " is empty");
  if (width % 2 || height % 2)
    throw InputError(path + ": frame size " + size_text(width, height) +
                     ": video is written as yuv420p, which needs an even width and height");
  if (!(std::isfinite(fps) && fps > 0)) throw InputError(path + ": fps must be a number > 0");
  const AVCodec* codec = choose_encoder(path, ext, opt.codec);
  m.encoder = codec->name;
  if (!takes_yuv420p(codec)) throw InputError(path + ": encoder " + m.encoder + " does not take yuv420p");

  AVFormatContext* raw = nullptr;
  m.check(avformat_alloc_output_context2(&raw, nullptr, muxer.c_str(), m.tmp.c_str()), "cannot set up the " + muxer + " muxer");
  m.oc.reset(raw);
  // Same frames, same bytes: no random Matroska segment id, no version strings.
  raw->flags |= AVFMT_FLAG_BITEXACT;
  m.stream = avformat_new_stream(raw, nullptr);
  m.enc.reset(avcodec_alloc_context3(codec));
  m.pkt.reset(av_packet_alloc());
  if (!m.stream || !m.enc || !m.pkt) throw std::bad_alloc();

  AVCodecContext& e = *m.enc;
  const AVRational rate = av_d2q(fps, 100000);
  e.width = width;
  e.height = height;
  e.pix_fmt = AV_PIX_FMT_YUV420P;
  e.sample_aspect_ratio = AVRational{1, 1};
  e.framerate = rate;
  e.time_base = av_inv_q(rate);
  e.thread_count = opt.threads;
  e.flags |= AV_CODEC_FLAG_BITEXACT;
  // What swscale writes by default (BT.601 matrix, limited range), tagged so
  // that players do not assume BT.709 for HD sizes; the frames are sRGB.
  e.colorspace = AVCOL_SPC_SMPTE170M;
  e.color_range = AVCOL_RANGE_MPEG;
  e.color_primaries = AVCOL_PRI_BT709;
  e.color_trc = AVCOL_TRC_IEC61966_2_1;
  if (av_opt_find(e.priv_data, "crf", nullptr, 0, 0)) {
    m.check(av_opt_set_double(e.priv_data, "crf", opt.crf, 0), "crf " + std::to_string(opt.crf));
  } else {
    // Fixed quantiser rather than the encoder's default bit rate (200 kb/s for
    // MPEG-4), which would smear a small marker at any frame size.
    e.flags |= AV_CODEC_FLAG_QSCALE;
    e.global_quality = FF_QP2LAMBDA * 2;
  }
  // libx264 164's AVX-512 code makes its output depend on something outside
  // the frames: on an AVX-512 CPU the same 30 frames gave one of two files,
  // about half the runs each; with AVX2 (or no asm at all) always the same.
  if (m.encoder == "libx264" && (av_get_cpu_flags() & AV_CPU_FLAG_AVX512))
    m.check(av_opt_set(e.priv_data, "x264-params", "asm=avx2", 0), "cannot set x264's instruction set");
  if (raw->oformat->flags & AVFMT_GLOBALHEADER) e.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  m.check(avcodec_open2(&e, codec, nullptr), "cannot open the " + m.encoder + " encoder");
  m.check(avcodec_parameters_from_context(m.stream->codecpar, &e), "cannot set up the video stream");
  m.stream->time_base = e.time_base;
  m.stream->avg_frame_rate = rate;

  m.check(avio_open(&raw->pb, ("file:" + m.tmp).c_str(), AVIO_FLAG_WRITE), "cannot create " + m.tmp);
  m.created = true;
  m.check(avformat_write_header(raw, nullptr), "cannot write the " + muxer + " header");

  m.rgb = libav::alloc_frame(AV_PIX_FMT_RGB24, width, height);
  m.yuv = libav::alloc_frame(AV_PIX_FMT_YUV420P, width, height);
  m.sws.reset(sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr,
                             nullptr, nullptr));
  if (!m.sws) throw InputError(path + ": cannot set up the RGB to yuv420p conversion");
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write(const tracker::Image& img) {
  Impl& m = *impl_;
  if (m.closed) throw std::logic_error(m.path + ": write after close");
  if (img.width != m.width || img.height != m.height)
    throw std::invalid_argument(m.path + ": frame " + std::to_string(m.frames) + " is " + size_text(img.width, img.height) +
                                ", the video " + size_text(m.width, m.height));
  const std::size_t row = 3 * static_cast<std::size_t>(m.width);
  for (int y = 0; y < m.height; ++y)
    std::memcpy(m.rgb->data[0] + static_cast<std::size_t>(y) * m.rgb->linesize[0], img.at(0, y), row);
  m.check(av_frame_make_writable(m.yuv.get()), "out of memory");  // the encoder may still hold the last one
  sws_scale(m.sws.get(), m.rgb->data, m.rgb->linesize, 0, m.height, m.yuv->data, m.yuv->linesize);
  m.yuv->pts = m.frames++;
  m.send(m.yuv.get());
}

void VideoWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.send(nullptr);
  m.check(av_write_trailer(m.oc.get()), "cannot finish " + m.tmp);
  m.check(avio_closep(&m.oc->pb), "cannot finish " + m.tmp);
  std::error_code ec;
  fs::rename(m.tmp, m.path, ec);
  if (ec) throw InputError(m.path + ": cannot rename " + m.tmp + " to it (" + ec.message() + ")");
  m.closed = true;
}

const std::string& VideoWriter::encoder() const { return impl_->encoder; }

}  // namespace millsim::render
