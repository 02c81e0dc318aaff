// Colour-marker tracker (analysis/tracker, docs/tracker.md) on synthetic frames:
// anti-aliased discs drawn by supersampling over a noisy background, so the true
// centre is known to far better than the 0.05 px the centroid must reach.
#include <gtest/gtest.h>

#include "test_io.hpp"
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "core/error.hpp"
#include "lab/csv_table.hpp"
#include "media/frame_source.hpp"
#include "media/png_io.hpp"
#include "tracker/colour_tracker.hpp"
#include "tracker/track_writer.hpp"

namespace fs = std::filesystem;
using namespace millsim;
using namespace millsim::tracker;

namespace {

constexpr std::uint8_t kBlue[3] = {30, 80, 220};  // the lab's blue patch, roughly

using millsim::test::error_of;
using millsim::test::read_text;
using millsim::test::TempDir;

// Uniform grey +- noise per channel, from a fixed seed.
Image background(int w, int h, int grey, int noise, unsigned seed = 12345) {
  Image img(w, h);
  std::mt19937 rng(seed);
  for (auto& c : img.rgb) c = static_cast<std::uint8_t>(std::clamp(grey + static_cast<int>(rng() % (2 * noise + 1)) - noise, 0, 255));
  return img;
}

// Coverage of pixel (x, y) (the unit square centred there) by the disc, 16 x 16 samples.
double coverage(int x, int y, double cx, double cy, double r) {
  constexpr int ss = 16;
  int in = 0;
  for (int j = 0; j < ss; ++j)
    for (int i = 0; i < ss; ++i) {
      const double px = x - 0.5 + (i + 0.5) / ss, py = y - 0.5 + (j + 0.5) / ss;
      in += (px - cx) * (px - cx) + (py - cy) * (py - cy) <= r * r;
    }
  return in / double(ss * ss);
}

// Blends the disc over what is there; returns the coverage-weighted centroid of
// the part inside the image (the "visible centroid").
std::array<double, 2> disc(Image& img, double cx, double cy, double r, const std::uint8_t* col = kBlue) {
  double sw = 0, su = 0, sv = 0;
  for (int y = std::max(0, int(cy - r) - 2); y <= std::min(img.height - 1, int(cy + r) + 2); ++y)
    for (int x = std::max(0, int(cx - r) - 2); x <= std::min(img.width - 1, int(cx + r) + 2); ++x) {
      const double c = coverage(x, y, cx, cy, r);
      if (c == 0) continue;
      std::uint8_t* p = img.at(x, y);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(c * col[k] + (1 - c) * p[k]));
      sw += c, su += c * x, sv += c * y;
    }
  return {su / sw, sv / sw};
}

// A shadow: every pixel of the rectangle at half its value (hue and saturation kept).
void shadow(Image& img, int x0, int y0, int x1, int y1) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      for (int k = 0; k < 3; ++k) img.at(x, y)[k] = static_cast<std::uint8_t>(std::lround(img.at(x, y)[k] * 0.5));
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }


}  // namespace

TEST(TrackerCentroid, SubPixelOnGreyAndDarkBackgrounds) {
  const double pos[][2] = {{40.0, 30.0}, {40.3, 30.7}, {51.25, 23.5}, {60.9, 45.1}, {34.55, 37.45}, {47.13, 28.91}};
  const double radii[] = {4.5, 7.0, 11.3};
  const int greys[] = {128, 25};
  double worst = 0, sum = 0;
  int n = 0;
  unsigned seed = 1;
  for (int grey : greys) {
    double worst_bg = 0;
    for (double r : radii)
      for (const auto& p : pos) {
        Image img = background(100, 80, grey, 4, seed++);
        disc(img, p[0], p[1], r);
        const std::vector<Blob> b = detect_blobs(img, TrackerConfig{});
        ASSERT_EQ(b.size(), 1u) << "grey " << grey << " r " << r << " at " << p[0] << ", " << p[1];
        const double e = std::hypot(b[0].u - p[0], b[0].v - p[1]);
        EXPECT_LT(e, 0.05) << "grey " << grey << " r " << r << " at " << p[0] << ", " << p[1];
        EXPECT_FALSE(b[0].touches_edge);
        EXPECT_LT(b[0].aspect, 1.2);
        worst = std::max(worst, e), worst_bg = std::max(worst_bg, e), sum += e, ++n;
      }
    std::printf("[ centroid ] background %3d +- 4: worst error %.4f px over %zu discs\n", grey, worst_bg,
                std::size(pos) * std::size(radii));
  }
  std::printf("[ centroid ] all: worst %.4f px, mean %.4f px (%d discs)\n", worst, sum / n, n);
}

TEST(TrackerCentroid, FluorescentYellowWithItsHueWindow) {
  const std::uint8_t yellow[3] = {235, 240, 40};
  TrackerConfig cfg;
  cfg.hue_min = 45, cfg.hue_max = 75;
  Image img = background(80, 60, 60, 4);
  disc(img, 30.4, 27.8, 6, yellow);
  disc(img, 60, 30, 6);  // a blue one, not this marker
  const std::vector<Blob> b = detect_blobs(img, cfg);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_LT(std::hypot(b[0].u - 30.4, b[0].v - 27.8), 0.05);
}

TEST(TrackerFilter, RejectsTooSmallAndTooLargeBlobs) {
  TrackerConfig cfg;
  cfg.min_area = 50, cfg.max_area = 2000;
  Image img = background(200, 120, 128, 4);
  disc(img, 20, 20, 2.5);     // ~20 px
  disc(img, 60, 60, 8);       // ~200 px
  disc(img, 140, 60, 35);     // ~3800 px
  const std::vector<Blob> b = detect_blobs(img, cfg);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].u, 60, 0.05);
  EXPECT_NEAR(b[0].v, 60, 0.05);
  EXPECT_GE(b[0].area, 150);
  // Each of the others on its own is seen when the filter allows it.
  cfg.min_area = 1, cfg.max_area = 10000;
  EXPECT_EQ(detect_blobs(img, cfg).size(), 3u);
}

TEST(TrackerFilter, RejectsElongatedStripe) {
  Image img = background(100, 60, 128, 4);
  for (int x = 10; x < 90; ++x)
    for (int y = 28; y < 32; ++y) std::memcpy(img.at(x, y), kBlue, 3);
  EXPECT_TRUE(detect_blobs(img, TrackerConfig{}).empty());
}

TEST(TrackerAssociation, TwoNearbyBlobsAreAmbiguousUnlessTheGatePicksOne) {
  auto two = [](double du) {
    Image img = background(120, 80, 128, 4);
    disc(img, 50 + du, 40, 6);
    disc(img, 72, 40, 6);
    return img;
  };
  Image one = background(120, 80, 128, 4);
  disc(one, 50, 40, 6);

  TrackerConfig cfg;
  {  // no previous position: two candidates -> ambiguous
    ColourTracker tr(cfg);
    const FrameResult r = tr.process(two(0), 0);
    EXPECT_EQ(r.status, Status::ambiguous);
    EXPECT_EQ(r.candidates, 2);
    EXPECT_TRUE(std::isnan(r.u));
  }
  {  // previous at 50: the 10 px gate holds only the near blob
    cfg.gate = 10;
    ColourTracker tr(cfg);
    EXPECT_EQ(tr.process(one, 0).status, Status::found);
    const FrameResult r = tr.process(two(2), 1 / 30.0);
    EXPECT_EQ(r.status, Status::found);
    EXPECT_NEAR(r.u, 52, 0.05);
    EXPECT_NEAR(r.v, 40, 0.05);
  }
  {  // a gate wide enough for both -> ambiguous again
    cfg.gate = 40;
    ColourTracker tr(cfg);
    EXPECT_EQ(tr.process(one, 0).status, Status::found);
    EXPECT_EQ(tr.process(two(2), 1 / 30.0).status, Status::ambiguous);
  }
}

TEST(TrackerAssociation, FrameWithoutBlobIsLostAndTheMarkerIsReacquired) {
  ColourTracker tr(TrackerConfig{});
  Image a = background(100, 80, 128, 4, 7);
  disc(a, 30, 30, 6);
  Image empty = background(100, 80, 128, 4, 8);
  Image far = background(100, 80, 128, 4, 9);
  disc(far, 80, 60, 6);  // beyond the 40 px gate from (30, 30)
  EXPECT_EQ(tr.process(a, 0).status, Status::found);
  const FrameResult lost = tr.process(empty, 0.1);
  EXPECT_EQ(lost.status, Status::lost);
  EXPECT_EQ(lost.candidates, 0);
  // After a lost frame there is no previous position, so one blob anywhere is taken.
  const FrameResult back = tr.process(far, 0.2);
  EXPECT_EQ(back.status, Status::found);
  EXPECT_NEAR(back.u, 80, 0.05);
  // A jump beyond the gate straight from a found frame is lost, not followed.
  ColourTracker tr2(TrackerConfig{});
  EXPECT_EQ(tr2.process(a, 0).status, Status::found);
  EXPECT_EQ(tr2.process(far, 0.1).status, Status::lost);
}

TEST(TrackerEdge, BlobCutByTheImageEdgeIsFoundAtItsVisibleCentroidAndFlagged) {
  Image img = background(100, 80, 128, 4);
  const auto vis = disc(img, 2.0, 40.0, 8);  // more than half of it outside, left
  const std::vector<Blob> b = detect_blobs(img, TrackerConfig{});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].touches_edge);
  EXPECT_NEAR(b[0].u, vis[0], 0.05);
  EXPECT_NEAR(b[0].v, vis[1], 0.05);
  EXPECT_GT(b[0].u, 2.0 + 1);  // the visible centroid, not the true centre
  std::printf("[ edge ] true centre u = 2.000, visible centroid %.3f, tracked %.3f\n", vis[0], b[0].u);
  ColourTracker tr(TrackerConfig{});
  const FrameResult r = tr.process(img, 0);
  EXPECT_EQ(r.status, Status::found);
  EXPECT_TRUE(r.at_edge);
}

TEST(TrackerShadow, HalfValueBlobIsFoundWithDefaultThresholds) {
  for (int grey : {128, 40}) {
    Image img = background(100, 80, grey, 4);
    disc(img, 45.37, 38.62, 7);
    shadow(img, 20, 15, 75, 65);
    const std::vector<Blob> b = detect_blobs(img, TrackerConfig{});
    ASSERT_EQ(b.size(), 1u) << "grey " << grey;
    const double e = std::hypot(b[0].u - 45.37, b[0].v - 38.62);
    EXPECT_LT(e, 0.05) << "grey " << grey;
    std::printf("[ shadow ] background %d, value x 0.5: error %.4f px\n", grey, e);
  }
}

TEST(TrackerCorrections, OverrideFramesAndReseedTheGate) {
  TempDir d("corr");
  write_text(d / "corr.csv", "# hand-checked\nframe,x_px,y_px\n1,12.5,13.5\n");
  const Corrections c = read_corrections(d / "corr.csv");
  ASSERT_EQ(c.size(), 1u);

  Image two = background(120, 80, 128, 4);
  disc(two, 15, 15, 5);
  disc(two, 45, 15, 5);
  TrackerConfig cfg;
  cfg.gate = 10;
  ColourTracker tr(cfg, c);
  EXPECT_EQ(tr.process(two, 0).status, Status::ambiguous);
  const FrameResult r1 = tr.process(two, 1 / 30.0);
  EXPECT_EQ(r1.status, Status::corrected);
  EXPECT_EQ(r1.u, 12.5);
  EXPECT_EQ(r1.v, 13.5);
  const FrameResult r2 = tr.process(two, 2 / 30.0);  // the correction seeds the gate
  EXPECT_EQ(r2.status, Status::found);
  EXPECT_NEAR(r2.u, 15, 0.05);

  write_text(d / "dup.csv", "frame,x_px,y_px\n1,1,1\n1,2,2\n");
  EXPECT_NE(error_of([&] { read_corrections(d / "dup.csv"); }).find("dup.csv:3"), std::string::npos);
  write_text(d / "frac.csv", "frame,x_px,y_px\n1.5,1,1\n");
  EXPECT_NE(error_of([&] { read_corrections(d / "frac.csv"); }).find("frame"), std::string::npos);
}

TEST(TrackerPng, RoundTripAndRgba) {
  TempDir d("png");
  Image img = background(37, 23, 100, 90, 3);
  write_png(img, d / "a.png");
  const Image back = read_png(d / "a.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgb, img.rgb);

  // An RGBA file (half transparent) reads as its RGB, alpha dropped.
  std::vector<std::uint8_t> rgba = {10, 20, 30, 128, 200, 100, 50, 0};
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  pi.width = 2, pi.height = 1, pi.format = PNG_FORMAT_RGBA;
  ASSERT_TRUE(png_image_write_to_file(&pi, (d / "rgba.png").c_str(), 0, rgba.data(), 0, nullptr));
  const Image r = read_png(d / "rgba.png");
  EXPECT_EQ(r.rgb, (std::vector<std::uint8_t>{10, 20, 30, 200, 100, 50}));

  write_text(d / "not.png", "hello");
  EXPECT_NE(error_of([&] { read_png(d / "not.png"); }).find("not.png"), std::string::npos);
  EXPECT_NE(error_of([&] { read_png(d / "missing.png"); }).find("missing.png: no such file"), std::string::npos);
}

TEST(TrackerConfigFile, ReadsKeysAndRefusesUnknownOrBadOnes) {
  TempDir d("cfg");
  write_text(d / "ok.toml",
             "hue_range = [340, 20]\nmin_saturation = 0.5\nmin_value = 0.2\nmin_area = 30\nmax_area = 900\n"
             "max_aspect = 2\ngate = 25.5\ncalibration = [[0.001, 0, -0.32], [0, -0.001, 0.24]]\n");
  const TrackerConfig c = read_tracker_config(d / "ok.toml");
  EXPECT_EQ(c.hue_min, 340);
  EXPECT_EQ(c.hue_max, 20);
  EXPECT_EQ(c.min_area, 30);
  EXPECT_EQ(c.max_area, 900);
  EXPECT_EQ(c.gate, 25.5);
  EXPECT_EQ(c.calibration[1][1], -0.001);
  EXPECT_EQ(c.calibration[0][2], -0.32);

  write_text(d / "bad_key.toml", "gate = 10\nhue_rnage = [200, 250]\n");
  const std::string e1 = error_of([&] { read_tracker_config(d / "bad_key.toml"); });
  EXPECT_NE(e1.find("bad_key.toml:2: hue_rnage: unknown key"), std::string::npos) << e1;

  const std::pair<std::string, std::string> bad[] = {
      {"min_saturation = 1.5\n", "min_saturation"}, {"min_area = 2.5\n", "min_area"},
      {"gate = -1\n", "gate"},                      {"hue_range = [10]\n", "hue_range"},
      {"max_area = 5\n", "max_area"},               {"calibration = [[1, 2, 3], [2, 4, 0]]\n", "calibration"},
      {"min_value = \"high\"\n", "min_value"}};
  for (const auto& [text, key] : bad) {
    write_text(d / "bad.toml", text);
    const std::string e = error_of([&] { read_tracker_config(d / "bad.toml"); });
    EXPECT_NE(e.find("bad.toml:1: " + key + ":"), std::string::npos) << text << " -> " << e;
  }
  EXPECT_NE(error_of([&] { read_tracker_config(d / "none.toml"); }).find("none.toml"), std::string::npos);
}

TEST(TrackerFolder, EmptyOrMissingFolderIsAnInputError) {
  TempDir d("empty");
  write_text(d / "notes.txt", "not a frame");
  EXPECT_NE(error_of([&] { PngFolderSource s(d.path.string(), 30); }).find("no .png frames"), std::string::npos);
  EXPECT_NE(error_of([&] { PngFolderSource s(d / "nope", 30); }).find("no such folder"), std::string::npos);
}

TEST(TrackerFolder, TracksAFolderAndWritesLabFormat) {
  TempDir d("run");
  fs::create_directories(d / "frames");
  // Written out of order: the source must sort by name.
  const int n = 6;
  for (int i = n - 1; i >= 0; --i) {
    Image img = background(100, 80, 128, 4, 100 + i);
    if (i != 3) disc(img, 20 + 5 * i, 40, 6);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", i);
    write_png(img, d / ("frames/" + std::string(name)));
  }
  PngFolderSource src(d / "frames", 25);
  ASSERT_EQ(src.size(), static_cast<std::size_t>(n));
  TrackerConfig cfg;
  cfg.calibration = {{{0.001, 0, -0.05}, {0, -0.001, 0.04}}};  // 1 mm/px, y up, axis at (50, 40)
  const std::vector<FrameResult> r = track(src, cfg, Corrections{{5, {45.0, 40.0}}});
  ASSERT_EQ(r.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(r[3].status, Status::lost);
  EXPECT_EQ(r[5].status, Status::corrected);
  EXPECT_DOUBLE_EQ(r[2].t, 2 / 25.0);
  EXPECT_NEAR(r[2].u, 30, 0.05);

  write_track(r, cfg.calibration, d / "track.csv");
  EXPECT_TRUE(fs::exists(d / "track_status.csv"));
  EXPECT_FALSE(fs::exists(d / "track.csv.tmp"));
  const lab::CsvTable t = lab::read_csv(d / "track.csv", {"t", "x", "y"});
  ASSERT_EQ(t.rows.size(), 5u);  // frame 3 has no row
  EXPECT_NEAR(t.rows[2][0], 2 / 25.0, 1e-12);
  EXPECT_NEAR(t.rows[2][1], 0.001 * 30 - 0.05, 1e-4);
  EXPECT_NEAR(t.rows[2][2], 0.0, 1e-4);
  EXPECT_NEAR(t.rows[3][0], 4 / 25.0, 1e-12);
  const std::string status = read_text(d / "track_status.csv");
  EXPECT_EQ(status.substr(0, status.find('\n')), "frame,t,u_px,v_px,status,edge");
  EXPECT_NE(status.find("\n3,0.12,,,lost,0\n"), std::string::npos) << status;
  EXPECT_NE(status.find("\n5,0.2,45,40,corrected,0\n"), std::string::npos) << status;

  PngFolderSource again(d / "frames", 25);
  EXPECT_NE(error_of([&] { track(again, cfg, Corrections{{9, {1.0, 1.0}}}); }).find("frame 9"), std::string::npos);
}
