// Camera footage of a run (render/camera_rig, degradation, exposure) and the
// render -> encode -> decode -> track -> compare loop of `millsim track-validate`
// (render/track_validation, docs/tracker.md), on a short lab-2d run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "render/camera_rig.hpp"
#include "render/degradation.hpp"
#include "render/track_validation.hpp"
#include "test_io.hpp"

using namespace millsim;
using namespace millsim::render;
namespace fs = std::filesystem;

namespace {

fs::path work_dir() {
  static const fs::path d = fs::temp_directory_path() / ("millsim_tv_" + std::to_string(::getpid()));
  return d;
}

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}


class TrackValidate : public ::testing::Test {
 protected:
  // One 3 s lab-2d run for the whole suite (about a second of simulation).
  static void SetUpTestSuite() {
    fs::create_directories(work_dir());
    run_file = (work_dir() / "lab2d.h5").string();
    const std::string cmd = std::string(MILLSIM_BINARY) + " run " + MILLSIM_SOURCE_DIR +
                            "/scenes/lab-2d.toml --duration 3 --quiet -o " + run_file + " > /dev/null 2>&1";
    ASSERT_EQ(sh(cmd), 0) << cmd;
    run = new RunData(read_run(run_file));
  }
  static void TearDownTestSuite() {
    delete run;
    run = nullptr;
    fs::remove_all(work_dir());
  }
  static double disk_mass() { return 0.0675; }  // any positive mass: the comparison is relative
  static std::string run_file;
  static RunData* run;
};
std::string TrackValidate::run_file;
RunData* TrackValidate::run = nullptr;

}  // namespace

TEST(Degradation, ParsesNamesValuesAndRefusesTheRest) {
  const Degradation none = parse_degradations("");
  EXPECT_FALSE(none.any());
  const Degradation d = parse_degradations("blur,noise=2.5,exposure,white=1.1:1:0.9,compress=28");
  EXPECT_NEAR(d.blur_s, 1.0 / 60, 1e-15);
  EXPECT_DOUBLE_EQ(d.noise, 2.5);
  EXPECT_DOUBLE_EQ(d.gain, 0.7);
  EXPECT_DOUBLE_EQ(d.white_balance[0], 1.1);
  EXPECT_DOUBLE_EQ(d.white_balance[2], 0.9);
  EXPECT_EQ(d.crf, 28);
  EXPECT_TRUE(d.any());
  for (const char* bad : {"fog", "noise=-1", "noise=abc", "white=1:2", "compress=99", "blur=2"}) {
    try {
      parse_degradations(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(bad).substr(0, 4)), std::string::npos) << e.what();
    }
  }
}

TEST(Degradation, SensorGainWhiteBalanceAndNoise) {
  tracker::Image img(200, 200);
  std::fill(img.rgb.begin(), img.rgb.end(), 100);
  Degradation d;
  d.gain = 0.5;
  d.white_balance = {1.2, 1.0, 0.8};
  tracker::Image a = img;
  apply_sensor(a, d, 0);
  EXPECT_EQ(a.at(5, 5)[0], 60);
  EXPECT_EQ(a.at(5, 5)[1], 50);
  EXPECT_EQ(a.at(5, 5)[2], 40);
  d = Degradation{};
  d.noise = 4;
  tracker::Image n1 = img, n2 = img, n3 = img;
  apply_sensor(n1, d, 3);
  apply_sensor(n2, d, 3);
  apply_sensor(n3, d, 4);
  EXPECT_EQ(n1.rgb, n2.rgb);  // same frame, same noise
  EXPECT_NE(n1.rgb, n3.rgb);  // another frame, other noise
  double s = 0, s2 = 0;
  for (std::uint8_t v : n1.rgb) s += v, s2 += double(v) * v;
  const double m = s / n1.rgb.size(), sd = std::sqrt(s2 / n1.rgb.size() - m * m);
  EXPECT_NEAR(m, 100, 0.1);
  EXPECT_NEAR(sd, std::sqrt(16 + 1.0 / 12), 0.1);  // Gaussian sigma 4 plus the rounding's uniform part
}

TEST_F(TrackValidate, FrameSceneAtInterpolatesBetweenSamples) {
  const PinholeCamera cam;
  const std::size_t k = 40;
  const FrameScene a = build_frame_scene(*run, k, cam), b = build_frame_scene(*run, k + 1, cam);
  const FrameScene at = build_frame_scene_at(*run, run->time[k], cam);
  const FrameScene mid = build_frame_scene_at(*run, 0.5 * (run->time[k] + run->time[k + 1]), cam);
  ASSERT_EQ(at.bodies.size(), a.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_LT((at.bodies[i].position - a.bodies[i].position).norm(), 1e-12);
    EXPECT_LT((mid.bodies[i].position - 0.5 * (a.bodies[i].position + b.bodies[i].position)).norm(), 1e-12);
    EXPECT_LT(mid.bodies[i].orientation.angularDistance(a.bodies[i].orientation.slerp(0.5, b.bodies[i].orientation)),
              1e-9);
  }
  EXPECT_NEAR(mid.mill_angle, 0.5 * (a.mill_angle + b.mill_angle), 1e-12);
  EXPECT_EQ(mid.markers.size(), 2u);
  EXPECT_EQ(mid.markers[0].colour, MarkerColour::blue);
  EXPECT_EQ(mid.markers[1].colour, MarkerColour::yellow);
}

TEST_F(TrackValidate, CalibrationInvertsThePinholeInItsPlane) {
  RigOptions o;
  o.to = 0.2;
  CameraRig rig(*run, o);
  EXPECT_EQ(rig.times().size(), 7u);  // 0, 1/30, ..., 6/30
  const double z0 = 0.09;
  const auto c = rig.calibration(z0);
  for (const Vec3& p : {Vec3(0.3, -0.2, z0), Vec3(-0.6, 0.1, z0)}) {
    const Projection q = project(rig.camera(), p);
    EXPECT_NEAR(c[0][0] * q.u + c[0][1] * q.v + c[0][2], p.x(), 1e-12);
    EXPECT_NEAR(c[1][0] * q.u + c[1][1] * q.v + c[1][2], p.y(), 1e-12);
  }
}

TEST_F(TrackValidate, Lab2dIdealFootageMeetsTheBars) {
  ValidationOptions o;
  const ValidationResult r = validate_tracking(*run, disk_mass(), o);
  EXPECT_EQ(r.frames, 90);
  EXPECT_GT(r.visible_frames, 60);
  EXPECT_GE(r.detection_rate, 0.99);
  EXPECT_LE(r.rmse_px, 1.0);
  EXPECT_EQ(r.found_hidden, 0);
  EXPECT_LE(std::abs(r.E_k.mean_rel_diff), 0.02);
  EXPECT_LE(std::abs(r.E_p.mean_rel_diff), 0.02);
  EXPECT_GT(r.E_k.samples, 50);
  std::printf("ideal: detection %.4f, rmse %.3f px / %.2f mm, p95 %.3f px, E_k %+.3f %%, E_p %+.3f %%\n",
              r.detection_rate, r.rmse_px, r.rmse_mm, r.p95_px, 100 * r.E_k.mean_rel_diff, 100 * r.E_p.mean_rel_diff);
}

TEST_F(TrackValidate, Lab2dDegradedFootageStillTracksWithLargerErrors) {
  ValidationOptions ideal, bad;
  ideal.rig.to = bad.rig.to = 1.5;  // blur draws 9 sub-frames a frame
  bad.rig.degrade = parse_degradations("blur,noise,exposure,white,compress");
  const ValidationResult a = validate_tracking(*run, disk_mass(), ideal);
  const ValidationResult b = validate_tracking(*run, disk_mass(), bad);
  EXPECT_GE(b.detection_rate, 0.95);
  EXPECT_GT(b.rmse_px, a.rmse_px);  // the degradations do degrade
  EXPECT_LE(b.rmse_px, 2.0);
  std::printf("degraded: detection %.4f, rmse %.3f px / %.2f mm, p95 %.3f px, E_k %+.3f %%, E_p %+.3f %%\n",
              b.detection_rate, b.rmse_px, b.rmse_mm, b.p95_px, 100 * b.E_k.mean_rel_diff, 100 * b.E_p.mean_rel_diff);
}

TEST_F(TrackValidate, CliWritesTheJsonAndRefusesBadDegradations) {
  const fs::path json = work_dir() / "tv.json", ann = work_dir() / "ann";
  ASSERT_EQ(sh(std::string(MILLSIM_BINARY) + " track-validate " + run_file + " --to 1 --json " + json.string() +
               " --annotate " + ann.string() + " > /dev/null 2>&1"),
            0);
  const nlohmann::json j = nlohmann::json::parse(millsim::test::read_text(json));
  for (const char* key : {"detection_rate", "rmse_px", "rmse_mm", "p95_px", "frames"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"].get<int>(), 31);
  EXPECT_FALSE(fs::is_empty(ann));
  const fs::path err = work_dir() / "err.txt";
  EXPECT_NE(sh(std::string(MILLSIM_BINARY) + " track-validate " + run_file + " --degrade fog > /dev/null 2> " + err.string()),
            0);
  const std::string e = millsim::test::read_text(err);
  EXPECT_NE(e.find("--degrade fog"), std::string::npos) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
}

TEST_F(TrackValidate, RenderCliWritesVideoFramesAndSidecarsCompletely) {
  const fs::path video = work_dir() / "clip.mp4", frames = work_dir() / "frames";
  ASSERT_EQ(sh(std::string(MILLSIM_BINARY) + " render " + run_file + " --to 0.5 --out " + video.string() + " --frames " +
               frames.string() + " > /dev/null 2>&1"),
            0);
  EXPECT_TRUE(fs::exists(video));
  for (const char* f : {"clip.truth.csv", "clip.camera.csv", "clip.tracker.toml"}) EXPECT_TRUE(fs::exists(work_dir() / f)) << f;
  for (const char* f : {"frame_00000.png", "frame_00015.png", "ground_truth.csv", "camera.csv", "tracker.toml"})
    EXPECT_TRUE(fs::exists(frames / f)) << f;
  EXPECT_FALSE(fs::exists(frames / "frame_00016.png"));
  EXPECT_FALSE(fs::exists(work_dir() / "frames.part"));
  // The track of the rendered video, with the written calibration, lands in metres.
  const fs::path track = work_dir() / "track.csv";
  ASSERT_EQ(sh(std::string(MILLSIM_BINARY) + " track " + video.string() + " --config " +
               (work_dir() / "clip.tracker.toml").string() + " --out " + track.string() + " > /dev/null 2>&1"),
            0);
  std::ifstream in(track);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "t,x,y");
  double t, x, y;
  char c1, c2;
  std::stringstream(row) >> t >> c1 >> x >> c2 >> y;
  EXPECT_LT(std::hypot(x, y), 0.762);
  EXPECT_GT(std::hypot(x, y), 0.3);
  // The same from the rim fitted in the first frame, without the written calibration.
  const fs::path rim_track = work_dir() / "rim.csv";
  ASSERT_EQ(sh(std::string(MILLSIM_BINARY) + " track " + video.string() + " --rim-calibration 0.762 --out " +
               rim_track.string() + " > /dev/null 2>&1"),
            0);
  std::ifstream rin(rim_track);
  std::getline(rin, header);
  std::getline(rin, row);
  double t2, x2, y2;
  std::stringstream(row) >> t2 >> c1 >> x2 >> c2 >> y2;
  EXPECT_NEAR(x2, x, 0.004);  // the rim plane lies 3 mm in front of the marker's: 0.2 % of scale
  EXPECT_NEAR(y2, y, 0.004);
  // A folder that is not a render's is not replaced.
  fs::create_directories(work_dir() / "mine");
  std::ofstream(work_dir() / "mine" / "notes.txt") << "keep";
  EXPECT_NE(sh(std::string(MILLSIM_BINARY) + " render " + run_file + " --to 0.1 --frames " +
               (work_dir() / "mine").string() + " > /dev/null 2>&1"),
            0);
  EXPECT_TRUE(fs::exists(work_dir() / "mine" / "notes.txt"));
}

TEST(CameraTable, TheScenesCameraSetsTheFootageAndBadValuesAreRefused) {
  const fs::path d = fs::temp_directory_path() / ("millsim_camtable_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string scene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
  const std::string run = (d / "r.h5").string();
  ASSERT_EQ(sh(std::string(MILLSIM_BINARY) + " run " + scene + " --duration 0.5 --quiet -o " + run +
               " --set simulation.settle_time=0.1 --set camera.width=320 --set camera.height=240 --set camera.fps=10"
               " > /dev/null 2>&1"),
            0);
  const RunData r = read_run(run);
  EXPECT_EQ(r.camera.width, 320);
  EXPECT_DOUBLE_EQ(r.camera.fps, 10);
  const RigOptions o = rig_options(r);
  CameraRig rig(r, o);
  EXPECT_EQ(rig.camera().width, 320);
  // Frames at 0, 0.1, ... up to the last output sample (just short of 0.5 s: whole steps).
  EXPECT_EQ(rig.times().size(), static_cast<std::size_t>(std::floor(r.time.back() * 10 + 1e-9)) + 1);
  EXPECT_EQ(rig.times().size(), 5u);
  const RigFrame f = rig.frame(0);
  EXPECT_EQ(f.image.width, 320);
  EXPECT_EQ(f.image.height, 240);
  const fs::path err = d / "err.txt";
  EXPECT_NE(sh(std::string(MILLSIM_BINARY) + " run " + scene + " --duration 0.1 --quiet -o " + (d / "bad.h5").string() +
               " --set camera.width=321 > /dev/null 2> " + err.string()),
            0);
  EXPECT_NE(millsim::test::read_text(err).find("camera.width"), std::string::npos) << millsim::test::read_text(err);
  EXPECT_FALSE(fs::exists(d / "bad.h5"));
  fs::remove_all(d);
}
