// Video output (media/video_writer) and input (media/video_source) through
// FFmpeg: a synthetic marker written to MP4/MKV/AVI and read back must keep its
// frame count, times and centroid; the writer is deterministic and leaves no
// partial file; bad files are one-line errors naming the file.
#include <gtest/gtest.h>

#include "test_io.hpp"
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.hpp"
#include "media/open_frame_source.hpp"
#include "media/video_source.hpp"
#include "media/video_writer.hpp"
#include "tracker/colour_tracker.hpp"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::tracker;

namespace {

constexpr int kW = 160, kH = 120, kFrames = 30;
constexpr double kRadius = 8;
constexpr std::uint8_t kBlue[3] = {30, 80, 220};  // the lab's blue patch, roughly
constexpr std::uint8_t kGrey = 128;

using millsim::test::error_of;
using millsim::test::read_text;
using millsim::test::TempDir;
using millsim::test::CliResult;
using millsim::test::run_millsim;

// Disc centre in frame k: 2 px a frame to the right, off the pixel grid.
std::array<double, 2> truth(int k) { return {30.3 + 2 * k, 60.4}; }

// Grey frame with the anti-aliased disc (coverage from 16 x 16 samples a pixel).
Image frame(int k) {
  Image img(kW, kH);
  std::fill(img.rgb.begin(), img.rgb.end(), kGrey);
  const auto [cx, cy] = truth(k);
  for (int y = int(cy - kRadius) - 1; y <= int(cy + kRadius) + 1; ++y)
    for (int x = int(cx - kRadius) - 1; x <= int(cx + kRadius) + 1; ++x) {
      int in = 0;
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
          const double px = x - 0.5 + (i + 0.5) / 16, py = y - 0.5 + (j + 0.5) / 16;
          in += (px - cx) * (px - cx) + (py - cy) * (py - cy) <= kRadius * kRadius;
        }
      const double c = in / 256.0;
      for (int ch = 0; ch < 3; ++ch) img.at(x, y)[ch] = static_cast<std::uint8_t>(std::lround(c * kBlue[ch] + (1 - c) * kGrey));
    }
  return img;
}

// Returns the encoder's name.
std::string write_clip(const std::string& path, int frames, render::VideoOptions opt = {}, double fps = 30) {
  render::VideoWriter w(path, kW, kH, fps, opt);
  for (int k = 0; k < frames; ++k) w.write(frame(k));
  w.close();
  return w.encoder();
}

struct Clip {
  std::vector<Image> frames;
  std::vector<double> t;
  double fps = 0;
};

Clip read_clip(const std::string& path) {
  VideoSource src(path);
  Clip c;
  c.fps = src.fps();
  Image img;
  double t = 0;
  while (src.next(img, t)) c.frames.push_back(img), c.t.push_back(t);
  return c;
}



std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(VideoRoundTrip, Mp4KeepsFramesTimesAndTheMarkerCentroid) {
  TempDir d;
  const std::string path = d / "clip.mp4";
  const std::string encoder = write_clip(path, kFrames);
  EXPECT_EQ(encoder, "libx264");
  const Clip c = read_clip(path);
  ASSERT_EQ(c.frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_DOUBLE_EQ(c.fps, 30);
  double worst_t = 0, worst_c = 0, worst_src = 0, abs_sum = 0;
  std::size_t values = 0;
  for (int k = 0; k < kFrames; ++k) {
    const Image& img = c.frames[k];
    ASSERT_EQ(img.width, kW);
    ASSERT_EQ(img.height, kH);
    worst_t = std::max(worst_t, std::abs(c.t[k] - k / 30.0));
    const Image src = frame(k);
    for (std::size_t i = 0; i < src.rgb.size(); ++i) abs_sum += std::abs(int(img.rgb[i]) - int(src.rgb[i]));
    values += src.rgb.size();
    const std::vector<Blob> b = detect_blobs(img, TrackerConfig{});
    ASSERT_EQ(b.size(), 1u) << "frame " << k;
    const auto [u, v] = truth(k);
    worst_c = std::max(worst_c, std::hypot(b[0].u - u, b[0].v - v));
    const std::vector<Blob> b0 = detect_blobs(src, TrackerConfig{});
    worst_src = std::max(worst_src, std::hypot(b0[0].u - u, b0[0].v - v));
  }
  const double mae = abs_sum / values;
  std::printf("[ video ] mp4 (%s, crf 18, %jd bytes): times off by at most %.2g s; centroid off by at most %.3f px "
              "(%.3f px on the source frames); mean abs error %.3f levels\n",
              encoder.c_str(), static_cast<std::intmax_t>(fs::file_size(path)), worst_t, worst_c, worst_src, mae);
  EXPECT_LT(worst_t, 1e-6);
  EXPECT_LT(worst_c, 0.2);
  EXPECT_LT(mae, 1.0);
}

TEST(VideoRoundTrip, MkvAndAviKeepTheFrameCount) {
  TempDir d;
  for (const std::string name : {"clip.mkv", "clip.avi"}) {
    write_clip(d / name, kFrames);
    const Clip c = read_clip(d / name);
    ASSERT_EQ(c.frames.size(), static_cast<std::size_t>(kFrames)) << name;
    EXPECT_NEAR(c.fps, 30, 1e-9) << name;
    double worst_t = 0, worst_c = 0;
    for (int k = 0; k < kFrames; ++k) {
      worst_t = std::max(worst_t, std::abs(c.t[k] - k / 30.0));
      const std::vector<Blob> b = detect_blobs(c.frames[k], TrackerConfig{});
      ASSERT_EQ(b.size(), 1u) << name << " frame " << k;
      worst_c = std::max(worst_c, std::hypot(b[0].u - truth(k)[0], b[0].v - truth(k)[1]));
    }
    std::printf("[ video ] %s: times off by at most %.2g s, centroid by at most %.3f px\n", name.c_str(), worst_t, worst_c);
    // Matroska stores times in ms.
    EXPECT_LT(worst_t, 0.5e-3 + 1e-9) << name;
    EXPECT_LT(worst_c, 0.2) << name;
  }
}

TEST(VideoRoundTrip, NonIntegerFrameRate) {
  TempDir d;
  write_clip(d / "ntsc.mp4", 10, {}, 30000.0 / 1001);
  const Clip c = read_clip(d / "ntsc.mp4");
  ASSERT_EQ(c.frames.size(), 10u);
  EXPECT_NEAR(c.fps, 30000.0 / 1001, 1e-9);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(c.t[k], k * 1001 / 30000.0, 1e-6) << k;
}

TEST(VideoWriter, SameFramesGiveIdenticalBytes) {
  TempDir d;
  for (const std::string ext : {".mp4", ".mkv", ".avi"}) {
    write_clip(d / ("a" + ext), kFrames);
    write_clip(d / ("b" + ext), kFrames);
    const std::string a = read_text(d / ("a" + ext)), b = read_text(d / ("b" + ext));
    EXPECT_GT(a.size(), 1000u) << ext;
    EXPECT_TRUE(a == b) << ext << ": " << a.size() << " vs " << b.size() << " bytes";
  }
}

TEST(VideoWriter, FileAppearsOnlyOnClose) {
  TempDir d;
  const std::string path = d / "clip.mp4";
  {
    render::VideoWriter w(path, kW, kH, 30);
    for (int k = 0; k < 5; ++k) w.write(frame(k));
    EXPECT_TRUE(fs::exists(path + ".part"));
    EXPECT_FALSE(fs::exists(path));
    w.close();
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(path + ".part"));
    w.close();  // a second close does nothing
    EXPECT_THROW(w.write(frame(0)), std::logic_error);
  }
  EXPECT_EQ(read_clip(path).frames.size(), 5u);
  // Interrupted: no partial file, and the older video is left as it was.
  const std::string before = read_text(path);
  {
    render::VideoWriter w(path, kW, kH, 30);
    for (int k = 0; k < 5; ++k) w.write(frame(k));
  }
  EXPECT_FALSE(fs::exists(path + ".part"));
  EXPECT_TRUE(read_text(path) == before);
  {
    render::VideoWriter w(d / "never.mkv", kW, kH, 30);
  }
  EXPECT_FALSE(fs::exists(d / "never.mkv"));
  EXPECT_FALSE(fs::exists(d / "never.mkv.part"));
}

TEST(VideoWriter, RefusesOddSizesUnknownExtensionsAndWrongFrames) {
  TempDir d;
  const std::string odd = error_of([&] { render::VideoWriter(d / "odd.mp4", 161, 120, 30); });
  EXPECT_NE(odd.find("odd.mp4"), std::string::npos) << odd;
  EXPECT_NE(odd.find("161x120"), std::string::npos) << odd;
  EXPECT_NE(odd.find("even"), std::string::npos) << odd;
  const std::string ext = error_of([&] { render::VideoWriter(d / "clip.mov", kW, kH, 30); });
  EXPECT_NE(ext.find("clip.mov: unknown video extension"), std::string::npos) << ext;
  EXPECT_NE(error_of([&] { render::VideoWriter(d / "clip.mp4", kW, kH, 0); }).find("fps"), std::string::npos);
  EXPECT_NE(error_of([&] { render::VideoWriter(d / "no/such/dir/clip.mp4", kW, kH, 30); }).find("cannot create"),
            std::string::npos);
  const std::string codec = error_of([&] { render::VideoWriter(d / "c.mp4", kW, kH, 30, {.codec = "nonesuch"}); });
  EXPECT_NE(codec.find("no video encoder named nonesuch"), std::string::npos) << codec;
  render::VideoWriter w(d / "clip.mp4", kW, kH, 30);
  EXPECT_THROW(w.write(Image(kW + 2, kH)), std::invalid_argument);
}

TEST(VideoSource, BadFilesAreErrorsNamingTheFile) {
  TempDir d;
  std::ofstream(d / "empty.mp4").close();
  std::ofstream(d / "text.mp4") << "this is not a video\n";
  {
    // A valid WAV file: 0.1 s of silence, audio only.
    std::ofstream wav(d / "sound.wav", std::ios::binary);
    const auto u32 = [&](std::uint32_t v) { wav.write(reinterpret_cast<const char*>(&v), 4); };
    const auto u16 = [&](std::uint16_t v) { wav.write(reinterpret_cast<const char*>(&v), 2); };
    const std::uint32_t bytes = 1600;
    wav << "RIFF";
    u32(36 + bytes);
    wav << "WAVEfmt ";
    u32(16), u16(1), u16(1), u32(8000), u32(16000), u16(2), u16(16);
    wav << "data";
    u32(bytes);
    wav << std::string(bytes, '\0');
  }
  write_clip(d / "noframes.avi", 0);
  const std::pair<std::string, std::string> cases[] = {
      {"missing.mp4", "missing.mp4: no such file"},
      {"empty.mp4", "empty.mp4: empty file"},
      {"text.mp4", "text.mp4: not a video file"},
      {"sound.wav", "sound.wav: no video stream"},
      {"noframes.avi", "noframes.avi: no video frame"},
  };
  for (const auto& [name, expect] : cases) {
    const std::string e = error_of([&] { VideoSource src(d / name); });
    std::printf("[ video ] %s -> %s\n", name.c_str(), e.c_str());
    EXPECT_NE(e.find(expect), std::string::npos) << e;
  }
  EXPECT_NE(error_of([&] { open_frame_source(d / "nothing", std::nullopt); }).find("nothing: no such file or folder"),
            std::string::npos);
}

TEST(VideoSource, FrameNamesAndGivenFps) {
  TempDir d;
  write_clip(d / "clip.mp4", 3);
  VideoSource src(d / "clip.mp4", 240.0);
  EXPECT_EQ(src.width(), kW);
  EXPECT_EQ(src.height(), kH);
  EXPECT_EQ(src.fps(), 240);
  Image img;
  double t = 0;
  EXPECT_EQ(src.frame_name(), "");
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(src.next(img, t));
    EXPECT_DOUBLE_EQ(t, k / 240.0);
  }
  EXPECT_EQ(src.frame_name(), d / "clip.mp4" + " frame 2");
  EXPECT_FALSE(src.next(img, t));
  EXPECT_FALSE(src.next(img, t));
}

TEST(VideoCli, TrackReadsAnMp4) {
  TempDir d;
  write_clip(d / "clip.mp4", kFrames);
  const CliResult r = run_millsim(d, "track " + d / "clip.mp4" + " --out " + d / "track.csv");
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::vector<std::string> status = lines(read_text(d / "track_status.csv"));
  ASSERT_EQ(status.size(), kFrames + 1u);
  for (int k = 1; k <= kFrames; ++k) EXPECT_NE(status[k].find(",found,"), std::string::npos) << status[k];
  // From the container's times, or t = frame / fps when --fps is given.
  EXPECT_EQ(lines(read_text(d / "track.csv"))[2].substr(0, 6), "0.0333");
  ASSERT_EQ(run_millsim(d, "track " + d / "clip.mp4" + " --fps 60 --out " + d / "track.csv").rc, 0);
  EXPECT_EQ(lines(read_text(d / "track.csv"))[2].substr(0, 6), "0.0166");
}

TEST(VideoCli, BadVideoIsOneLineOnStderr) {
  TempDir d;
  std::ofstream(d / "empty.mp4").close();
  std::ofstream(d / "text.mp4") << "this is not a video\n";
  for (const std::string name : {"missing.mp4", "empty.mp4", "text.mp4"}) {
    const CliResult r = run_millsim(d, "track " + d / name + " --out " + d / "track.csv");
    EXPECT_NE(r.rc, 0) << name;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "track.csv"));
  }
}

TEST(VideoCli, VideoWithoutTheMarkerIsAnError) {
  TempDir d;
  {
    render::VideoWriter w(d / "grey.mp4", kW, kH, 30);
    Image img(kW, kH);
    std::fill(img.rgb.begin(), img.rgb.end(), kGrey);
    for (int k = 0; k < 10; ++k) w.write(img);
    w.close();
  }
  const CliResult r = run_millsim(d, "track " + d / "grey.mp4" + " --out " + d / "track.csv");
  EXPECT_NE(r.rc, 0);
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("no marker found in any of its 10 frames"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "track.csv"));
  // The blue clip tracked with a yellow hue window finds nothing either.
  write_clip(d / "clip.mp4", kFrames);
  std::ofstream(d / "yellow.toml") << "hue_range = [45, 75]\n";
  const CliResult y = run_millsim(d, "track " + d / "clip.mp4" + " --config " + d / "yellow.toml" + " --out " + d / "track.csv");
  EXPECT_NE(y.rc, 0);
  EXPECT_NE(y.err.find("hue window [45, 75]"), std::string::npos) << y.err;
}

TEST(VideoCli, WrongCalibrationFileIsAnError) {
  TempDir d;
  write_clip(d / "clip.mp4", 5);
  std::ofstream(d / "singular.toml") << "calibration = [[0.001, 0.002, 0], [0.002, 0.004, 0]]\n";
  std::ofstream(d / "short.toml") << "calibration = [[0.001, 0], [0, -0.001]]\n";
  for (const std::string name : {"singular.toml", "short.toml", "missing.toml"}) {
    const CliResult r = run_millsim(d, "track " + d / "clip.mp4" + " --config " + d / name + " --out " + d / "track.csv");
    EXPECT_NE(r.rc, 0) << name;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "track.csv"));
  }
}
