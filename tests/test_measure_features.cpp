// measure's zones, track_profile, gyro_clip and drive_torque sections (docs/measurands.md):
// hand-made series with known answers, and a run against its export as a lab folder,
// which must give the same numbers since both go through one BodySeries.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "lab/lab_import.hpp"
#include "measure/drive_torque.hpp"
#include "measure/gyro_clip.hpp"
#include "measure/spectrum.hpp"
#include "measure/track_zones.hpp"
#include "test_io.hpp"

namespace millsim::measure {
namespace {

constexpr double kTau = 1 / 30.0;

// A body in a mill of R = 0.3 m at 75 % of critical speed: omega R = 0.75 sqrt(9.81 * 0.3)
// = 1.2866 m/s, so the cascade threshold is v_x < -0.32166 m/s.
BodySeries mill_body() {
  BodySeries b;
  b.source = "synthetic";
  b.mass = 0.5;
  b.inertia = Vec3(0.002, 0.001, 0.002).asDiagonal();
  b.mill_radius = 0.3;
  b.mill_speed_percent = 75;
  b.lifters = 8;
  return b;
}

void add_track(BodySeries& b, const Vec3& p) {
  b.track.t.push_back(b.track.t.size() * kTau);
  b.track.v.push_back(p);
}

// A point at r from the axis, theta degrees from the lowest shell point towards +x.
Vec3 at(double r, double theta_deg) {
  const double a = theta_deg * M_PI / 180;
  return Vec3(r * std::sin(a), -r * std::cos(a), 0);
}

TEST(TrackZones, KnownSamplesInEachZone) {
  BodySeries b = mill_body();
  // 10 samples at the toe (-30 deg), 20 in the bed (0), 30 at the shoulder (60), then 10
  // moving -x at 1 m/s from the shoulder point (against the shell's motion by 0.5 to
  // 0.93 m/s along the way, beyond 0.25 omega R = 0.32 m/s), and one last sample (no difference).
  // The steps between blocks go +x, so each block's last sample keeps its block's zone.
  const Vec3 toe = at(0.25, -30), bed = at(0.25, 0), shoulder = at(0.25, 60);
  for (int k = 0; k < 10; ++k) add_track(b, toe);
  for (int k = 0; k < 20; ++k) add_track(b, bed);
  for (int k = 0; k < 30; ++k) add_track(b, shoulder);
  for (int k = 0; k <= 10; ++k) add_track(b, shoulder - Vec3(1.0 * kTau * k, 0, 0));
  const TrackZones z = track_zones(b, 0, 1e300);
  EXPECT_EQ(z.samples, 70u);
  EXPECT_DOUBLE_EQ(z.toe, 10.0 / 70);
  EXPECT_DOUBLE_EQ(z.bed, 20.0 / 70);
  EXPECT_DOUBLE_EQ(z.shoulder, 30.0 / 70);
  EXPECT_DOUBLE_EQ(z.cascade, 10.0 / 70);
  // The window: samples 10 to 29 (t = 1/3 .. 29/30 s, both ends of each difference inside).
  const TrackZones w = track_zones(b, 10 * kTau - 1e-9, 29 * kTau + 1e-9);
  EXPECT_EQ(w.samples, 19u);
  EXPECT_DOUBLE_EQ(w.bed, 1.0);

  const nlohmann::json j = to_json(z);
  EXPECT_EQ(j["samples"].get<int>(), 70);
  EXPECT_DOUBLE_EQ(j["fractions"]["cascade"].get<double>() + j["fractions"]["shoulder"].get<double>() +
                       j["fractions"]["toe"].get<double>() + j["fractions"]["bed"].get<double>(),
                   1.0);
  EXPECT_NE(j["definition"].get<std::string>().find("v . t < -0.25 omega R"), std::string::npos) << j["definition"];
}

TEST(TrackZones, CascadeThresholdAndOrder) {
  BodySeries b = mill_body();
  // In the bed (theta = 0, where the shell moves +x): -0.30 m/s is slower than
  // 0.25 omega R = 0.3217 m/s against the shell, -0.35 faster. At the toe (theta = -40)
  // the shell moves along t = (cos 40, -sin 40): -0.45 m/s along x is 0.345 m/s against it.
  const Vec3 p = at(0.25, 0), q = at(0.25, -40);
  add_track(b, p);
  add_track(b, p - Vec3(0.30 * kTau, 0, 0));  // sample 0: bed
  add_track(b, p);                            // sample 1: +x, bed (from p - ...)
  add_track(b, p - Vec3(0.35 * kTau, 0, 0));  // sample 2: cascade
  add_track(b, q);                            // sample 3: moves -x fast: cascade
  add_track(b, q - Vec3(0.45 * kTau, 0, 0));  // sample 4: cascade at the toe
  add_track(b, q);                            // sample 5: +x, toe; the last position
  const TrackZones z = track_zones(b, 0, 1e300);
  EXPECT_EQ(z.samples, 6u);
  EXPECT_DOUBLE_EQ(z.bed, 2.0 / 6);
  EXPECT_DOUBLE_EQ(z.cascade, 3.0 / 6);
  EXPECT_DOUBLE_EQ(z.toe, 1.0 / 6);
  EXPECT_DOUBLE_EQ(z.shoulder, 0.0);
}

TEST(TrackZones, ABodyCarriedUpTheRisingSideIsNotCascade) {
  BodySeries b = mill_body();
  // Carried with the shell at 140 degrees (above y = 0.25 R): v = omega z x r has
  // v_x = -omega y < -0.25 omega R, yet it moves with the shell: shoulder, not cascade.
  const double R = b.mill_radius, omega = b.mill_speed_percent / 100.0 * std::sqrt(9.81 / R);
  const Vec3 p = at(0.9 * R, 140);
  ASSERT_GT(p.y(), 0.25 * R);
  const Vec3 v(-omega * p.y(), omega * p.x(), 0);
  ASSERT_LT(v.x(), -0.25 * omega * R);
  add_track(b, p);
  add_track(b, p + v * kTau);
  const TrackZones z = track_zones(b, 0, 1e300);
  EXPECT_EQ(z.samples, 1u);
  EXPECT_DOUBLE_EQ(z.shoulder, 1.0);
  EXPECT_DOUBLE_EQ(z.cascade, 0.0);
}

TEST(TrackProfile, PercentilesOfTheRimAngles) {
  BodySeries b = mill_body();
  // 11 samples near the shell (r = 0.25 >= 0.6 R = 0.18) at 0, 10, ..., 100 degrees;
  // type-7 percentiles: h = 10 * 0.05 = 0.5 -> 5 deg, h = 10 * 0.95 = 9.5 -> 95 deg.
  for (int k = 0; k <= 10; ++k) add_track(b, at(0.25, 10.0 * k));
  // 5 samples in the mill's middle at -90 deg (r = 0.1): not rim samples, or the toe would be -90.
  for (int k = 0; k < 5; ++k) add_track(b, at(0.1, -90));
  add_track(b, Vec3(0, 0, 0));  // last: no forward difference, not counted
  const TrackProfile p = track_profile(b, 0, 1e300);
  EXPECT_EQ(p.samples, 16u);
  EXPECT_EQ(p.rim_samples, 11u);
  ASSERT_TRUE(p.toe_deg && p.shoulder_deg);
  EXPECT_NEAR(*p.toe_deg, 5.0, 1e-12);
  EXPECT_NEAR(*p.shoulder_deg, 95.0, 1e-12);

  // The centroid: four corners of a square, centre (0.15, -0.15).
  BodySeries c = mill_body();
  for (const Vec3& v : {Vec3(0.1, -0.2, 0), Vec3(0.2, -0.2, 0), Vec3(0.2, -0.1, 0), Vec3(0.1, -0.1, 0), Vec3(0, 0, 0)})
    add_track(c, v);
  const TrackProfile q = track_profile(c, 0, 1e300);
  EXPECT_EQ(q.samples, 4u);
  EXPECT_NEAR(q.x_mean, 0.15, 1e-15);
  EXPECT_NEAR(q.y_mean, -0.15, 1e-15);
  EXPECT_EQ(q.rim_samples, 3u);  // (0.1, -0.1) is 0.1414 m from the axis, inside 0.6 R = 0.18 m
  const nlohmann::json j = to_json(q);
  EXPECT_TRUE(j["toe_deg"].is_number());

  // Nothing near the shell: no angles.
  BodySeries m = mill_body();
  for (int k = 0; k < 4; ++k) add_track(m, Vec3(0.01 * k, 0, 0));
  const TrackProfile e = track_profile(m, 0, 1e300);
  EXPECT_FALSE(e.toe_deg);
  EXPECT_TRUE(to_json(e)["shoulder_deg"].is_null());
}

TEST(TrackProfile, OuterRadiusIsThe99thPercentileOfTheRadius) {
  BodySeries b = mill_body();
  // 21 samples at r = 0, 0.01, ..., 0.20 m, at angles that do not matter; type 7:
  // h = 20 * 0.99 = 19.8 -> 0.198 m. The last sample has no forward difference.
  for (int k = 0; k <= 20; ++k) add_track(b, at(0.01 * k, 37.0 * k));
  add_track(b, at(0.29, 0));
  const TrackProfile p = track_profile(b, 0, 1e300);
  EXPECT_EQ(p.samples, 21u);
  EXPECT_NEAR(p.r_outer, 0.198, 1e-12);
  EXPECT_NEAR(to_json(p)["r_outer_m"].get<double>(), 0.198, 1e-12);
}

void add_gyro(BodySeries& b, const Vec3& w) {
  b.gyro.t.push_back(b.gyro.t.size() * 1e-3);
  b.gyro.v.push_back(w);
}

TEST(GyroClip, FractionAtAKnownRange) {
  BodySeries b = mill_body();
  b.gyro_range = 5.0;
  b.gyro_range_source = "meta";
  // 100 samples: z at +5 on 10, at -5 on 5; x at 5 on 3, one of them with z at 5 too;
  // z at 4.999996 (within 1e-6 of 5: at the range) on 1, at 4.99999 (2e-6 below) on 1.
  for (int k = 0; k < 10; ++k) add_gyro(b, Vec3(k == 0 ? 5.0 : 0.1, 0.2, 5.0));
  for (int k = 0; k < 5; ++k) add_gyro(b, Vec3(0.1, 0.2, -5.0));
  for (int k = 0; k < 2; ++k) add_gyro(b, Vec3(-5.0, 0.2, 1.0));
  add_gyro(b, Vec3(0, 0, 4.999996));
  add_gyro(b, Vec3(0, 0, 4.99999));
  while (b.gyro.t.size() < 100) add_gyro(b, Vec3(0.3, -0.4, 2.0));
  const GyroClip c = gyro_clip(b, 0, 1e300);
  EXPECT_EQ(c.range_source, "meta");
  ASSERT_TRUE(c.range);
  EXPECT_EQ(*c.range, 5.0);
  EXPECT_EQ(c.samples, 100u);
  EXPECT_DOUBLE_EQ(c.per_axis[0], 0.03);
  EXPECT_DOUBLE_EQ(c.per_axis[1], 0.0);
  EXPECT_DOUBLE_EQ(c.per_axis[2], 0.16);
  EXPECT_DOUBLE_EQ(c.any_axis, 0.18);  // 16 on z, 3 on x, one on both
  // The window: the first 15 samples only.
  const GyroClip w = gyro_clip(b, 0, 14.5e-3);
  EXPECT_EQ(w.samples, 15u);
  EXPECT_DOUBLE_EQ(w.any_axis, 1.0);
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["range_rad_s"].get<double>(), 5.0);
  EXPECT_EQ(j["fraction_per_axis"].size(), 3u);
}

// 1000 samples: x and y distinct (their maxima occur once), z distinct below 2.4 except
// `clipped` samples at exactly +-2.5.
BodySeries plateau_body(int clipped) {
  BodySeries b = mill_body();
  for (int k = 0; k < 1000; ++k) {
    const double z = k < clipped ? (k % 2 ? 2.5 : -2.5) : 2.4 * k / 1000.0;
    add_gyro(b, Vec3(1e-3 * k, -2e-3 * k, z));
  }
  return b;
}

TEST(GyroClip, PlateauEstimateFindsAClippedAxis) {
  const GyroClip c = gyro_clip(plateau_body(20), 0, 1e300);
  EXPECT_EQ(c.range_source, "plateau");
  ASSERT_TRUE(c.range);
  EXPECT_EQ(*c.range, 2.5);
  EXPECT_DOUBLE_EQ(c.per_axis[2], 0.02);
  EXPECT_DOUBLE_EQ(c.per_axis[0], 0.0);  // x's max (0.999) is below the range
  EXPECT_DOUBLE_EQ(c.per_axis[1], 0.0);  // y's (1.998) too
  EXPECT_DOUBLE_EQ(c.any_axis, 0.02);
  // Exactly 1 % is a plateau.
  const GyroClip e = gyro_clip(plateau_body(10), 0, 1e300);
  EXPECT_EQ(e.range_source, "plateau");
  EXPECT_DOUBLE_EQ(e.any_axis, 0.01);
}

TEST(GyroClip, PlateauEstimateLeavesAnUnclippedGyroAlone) {
  // 9 of 1000 at the top (0.9 %): no plateau; a zero axis is no plateau either.
  BodySeries b = plateau_body(9);
  for (Vec3& w : b.gyro.v) w.y() = 0;
  const GyroClip c = gyro_clip(b, 0, 1e300);
  EXPECT_EQ(c.range_source, "none");
  EXPECT_FALSE(c.range);
  EXPECT_EQ(c.any_axis, 0.0);
  EXPECT_EQ(c.per_axis, (std::array<double, 3>{0, 0, 0}));
  EXPECT_TRUE(to_json(c)["range_rad_s"].is_null());
}

TEST(DriveTorque, MeanAndSharesOverTheWindow) {
  BodySeries b = mill_body();
  DriveTorque d;
  d.source = "torque.csv";
  d.part_names = {"shell", "back", "front"};
  d.part_torque.resize(3);
  for (int k = 0; k < 10; ++k) {
    d.t.push_back(0.5 * k);
    d.torque.push_back(10 + k);
    d.part_torque[0].push_back(8 + k);  // the shell takes all but 2 N m
    d.part_torque[1].push_back(1.5);
    d.part_torque[2].push_back(0.5);
  }
  b.drive_torque = d;
  // t in [1, 2.5]: samples 2..5, torque 12..15, mean 13.5; shell 11.5 / 13.5.
  const DriveTorqueMean m = drive_torque_mean(b, 1.0, 2.5);
  EXPECT_EQ(m.samples, 4u);
  EXPECT_DOUBLE_EQ(m.mean, 13.5);
  ASSERT_EQ(m.shares.size(), 3u);
  EXPECT_EQ(m.shares[0].first, "shell");
  EXPECT_DOUBLE_EQ(m.shares[0].second, 11.5 / 13.5);
  EXPECT_DOUBLE_EQ(m.shares[1].second, 1.5 / 13.5);
  EXPECT_DOUBLE_EQ(m.shares[2].second, 0.5 / 13.5);
  const nlohmann::json j = to_json(m);
  EXPECT_EQ(j["source"], "torque.csv");
  EXPECT_DOUBLE_EQ(j["shares"]["front"].get<double>(), 0.5 / 13.5);
  // No parts: an empty object. No samples in the window: an InputError.
  b.drive_torque->part_names.clear();
  b.drive_torque->part_torque.clear();
  EXPECT_TRUE(to_json(drive_torque_mean(b, 0, 100))["shares"].is_object());
  EXPECT_TRUE(to_json(drive_torque_mean(b, 0, 100))["shares"].empty());
  EXPECT_NE(test::error_of([&] { drive_torque_mean(b, 20, 30); }).find("no drive-torque samples"), std::string::npos);
  b.drive_torque.reset();
  EXPECT_NE(test::error_of([&] { drive_torque_mean(b, 0, 100); }).find("no drive torque"), std::string::npos);
}

TEST(DriveTorque, SpectrumOfASeriesFindsItsHarmonics) {
  // 1 Hz mill, 128 Hz samples (a step exact in binary), 64 s: torque = 100 + 3 sin(2 pi t)
  // + 1 sin(2 pi 8 t). The 8-revolution segments (1024 samples) put both on a bin.
  std::vector<double> t, tau;
  for (int k = 0; k < 8192; ++k) {
    t.push_back(k / 128.0);
    tau.push_back(100 + 3 * std::sin(2 * M_PI * t.back()) + std::sin(2 * M_PI * 8 * t.back()));
  }
  const Spectrum s = torque_spectrum(t, tau, 1.0, 8, 0.0, "synthetic");
  // The window is the symmetric Hann (cos(2 pi k / (seg - 1))), not quite periodic in a
  // segment: a tone on a bin reads about 4e-6 short and leaks 2e-5 of itself to 2 f_mill.
  EXPECT_NEAR(s.a1, 3.0, 3e-4);
  EXPECT_NEAR(s.a_lifters, 1.0, 1e-4);
  EXPECT_LT(s.a2, 1e-3);
  EXPECT_EQ(s.segments, 15);
  EXPECT_NE(test::error_of([&] { torque_spectrum(t, tau, 1.0, 8, 63.9, "LAB/torque.csv"); }).find("LAB/torque.csv: too little"),
            std::string::npos);
  // A window's end is kept too (a measure --to, a diagnosis's pieces): the first 32 s
  // only, from a record whose second half has no lifter tone.
  for (std::size_t k = 4096; k < tau.size(); ++k) tau[k] = 100 + 3 * std::sin(2 * M_PI * t[k]);
  const Spectrum h = torque_spectrum(t, tau, 1.0, 8, 0.0, "synthetic", 32.0 - 1e-9);
  EXPECT_EQ(h.segments, 7);
  EXPECT_NEAR(h.a_lifters, 1.0, 1e-4);
  // The whole record: the tone in about half the segments, sqrt(1/2) of its amplitude.
  EXPECT_NEAR(torque_spectrum(t, tau, 1.0, 8, 0.0, "synthetic").a_lifters, std::sqrt(0.5), 0.05);
}

// ---- a run against its lab export --------------------------------------------

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
const std::string kShort = " -q --set simulation.duration=3.0 --set simulation.settle_time=0.5 --set measure.from=1.0";

nlohmann::json measure_json(const test::TempDir& d, const std::string& input, const std::string& out,
                            const std::string& extra = "") {
  const test::CliResult m = test::run_millsim(d, "measure " + input + extra + " --json " + d / out);
  EXPECT_EQ(m.rc, 0) << m.err;
  return nlohmann::json::parse(test::read_text(d / out));
}

TEST(ExportLabFeatures, LabFolderMeasuresLikeTheRun) {
  test::TempDir d;
  const test::CliResult r = test::run_millsim(d, "run " + kScene + " --out " + d / "r.h5" + kShort);
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json run = measure_json(d, d / "r.h5", "r.json", " --body disk_1");
  ASSERT_EQ(test::run_millsim(d, "export-lab " + d / "r.h5" + " --body disk_1 --out " + d / "lab").rc, 0);
  ASSERT_EQ(test::run_millsim(d, "export-lab " + d / "r.h5" + " --body disk_1 --gyro-range-known --out " + d / "known").rc, 0);
  EXPECT_EQ(test::read_text(d / "lab/meta.toml").find("gyro_range"), std::string::npos);
  EXPECT_NE(test::read_text(d / "known/meta.toml").find("gyro_range = 5.23"), std::string::npos);
  const std::string from = " --from " + run["window_s"][0].dump();
  const nlohmann::json lab = measure_json(d, d / "lab", "l.json", from);
  const nlohmann::json known = measure_json(d, d / "known", "k.json", from);

  // The drive torque: the lab's torque.csv holds the run's series to the last digit.
  const auto& dt = run["drive_torque"];
  ASSERT_TRUE(dt.contains("mean_Nm")) << dt;
  EXPECT_EQ(dt["source"], "run");
  EXPECT_EQ(lab["drive_torque"]["source"], "torque.csv");
  EXPECT_GT(dt["mean_Nm"].get<double>(), 0.0);
  EXPECT_EQ(lab["drive_torque"]["mean_Nm"].get<double>(), dt["mean_Nm"].get<double>());
  EXPECT_EQ(lab["drive_torque"]["samples"], dt["samples"]);
  EXPECT_EQ(lab["drive_torque"]["shares"], dt["shares"]);
  ASSERT_TRUE(dt["shares"].contains("shell")) << dt;
  double shares = 0;
  for (const auto& [k, v] : dt["shares"].items()) shares += v.get<double>();
  EXPECT_NEAR(shares, 1.0, 1e-9);  // the parts add up to /mill/torque

  // Zones and the track profile: the same track, the same numbers.
  EXPECT_EQ(lab["zones"], run["zones"]);
  EXPECT_EQ(lab["track_profile"], run["track_profile"]);
  EXPECT_GT(run["zones"]["samples"].get<int>(), 50);
  const auto& f = run["zones"]["fractions"];
  EXPECT_NEAR(f["cascade"].get<double>() + f["shoulder"].get<double>() + f["toe"].get<double>() + f["bed"].get<double>(),
              1.0, 1e-12);

  // The two rolling measurands: the same track and gyro, the same numbers; the run's
  // disk (a cylinder, symmetric about its body y) has an axis the lab's meta.toml keeps.
  EXPECT_EQ(lab["carried"], run["carried"]);
  EXPECT_EQ(lab["gyro_off_axis"], run["gyro_off_axis"]);
  EXPECT_EQ(run["gyro_off_axis"]["symmetry_axis"].get<int>(), 1) << run["gyro_off_axis"];
  EXPECT_GT(run["gyro_off_axis"]["rms_rad_s"].get<double>(), 0.0);
  // The gyro's bias check: the lab's meta.toml carries the accelerometers' offsets.
  EXPECT_EQ(lab["gyro_accel_bias"], run["gyro_accel_bias"]);
  ASSERT_TRUE(run["gyro_accel_bias"].contains("bias_rad_s")) << run["gyro_accel_bias"];
  EXPECT_NEAR(run["gyro_accel_bias"]["baseline_m"].get<double>(), 0.06, 0.003);  // offsets +-0.03 m along x
  EXPECT_LT(std::abs(run["gyro_accel_bias"]["bias_rad_s"][1].get<double>()), 0.01);  // the scene's gyro has no bias

  // The gyro: the run knows its range from the scene, the lab with --gyro-range-known from
  // meta.toml; both count the same samples.
  EXPECT_EQ(run["gyro_clip"]["range_source"], "scene");
  EXPECT_EQ(run["gyro_clip"]["range_rad_s"].get<double>(), 5.23);
  EXPECT_EQ(known["gyro_clip"]["range_source"], "meta");
  EXPECT_EQ(known["gyro_clip"]["fraction_any_axis"], run["gyro_clip"]["fraction_any_axis"]);
  EXPECT_EQ(known["gyro_clip"]["fraction_per_axis"], run["gyro_clip"]["fraction_per_axis"]);
  // Without the range the lab estimates it: where the run clipped 1 % or more, the plateau
  // is the range and the count is the same.
  std::printf("gyro clip: run %s; lab %s\n", run["gyro_clip"].dump().c_str(), lab["gyro_clip"].dump().c_str());
  if (run["gyro_clip"]["fraction_any_axis"].get<double>() >= 0.01) {
    EXPECT_EQ(lab["gyro_clip"]["range_source"], "plateau");
    EXPECT_EQ(lab["gyro_clip"]["range_rad_s"].get<double>(), 5.23);
    EXPECT_EQ(lab["gyro_clip"]["fraction_any_axis"], run["gyro_clip"]["fraction_any_axis"]);
  }

  // The spectrum from torque.csv: f_mill from meta.toml's speed is the run's omega_steady.
  ASSERT_TRUE(run["drive_torque_spectrum"].contains("f_mill_Hz")) << run["drive_torque_spectrum"];
  EXPECT_EQ(lab["drive_torque_spectrum"], run["drive_torque_spectrum"]);

  // A lab folder without torque.csv says so, in the style of the other missing sections.
  std::filesystem::remove(d / "lab/torque.csv");
  const nlohmann::json bare = measure_json(d, d / "lab", "b.json", from);
  EXPECT_EQ(bare["drive_torque"], (nlohmann::json{{"error", "no torque.csv"}}));
  EXPECT_EQ(bare["zones"], run["zones"]);
}

// The outer radius sees the body's size: a disk on the shell of a mill with no other
// charge has its centre at R - d/2, pressed into the shell by its weight, the second
// instrumented disk and the lifters' knocks (m g / k_n alone is 0.65 mm at lab-2d's
// 1e4 N/m; the 99th percentile sits 2 to 3 mm out). Run at two diameters, each outer
// radius must lie beyond R - d/2 by less than 5 mm, and the overlap being the same
// for both, their difference must be half the diameters' difference.
TEST(TrackProfile, OuterRadiusOfALoneDiskIsTheShellLessItsRadius) {
  test::TempDir d;
  const double R = 0.762, sag = 0.005;
  double r_outer[2];
  const double dia[2] = {0.115, 0.125};
  for (int i = 0; i < 2; ++i) {
    const std::string run = "r" + std::to_string(i) + ".h5";
    char set[96];
    std::snprintf(set, sizeof set, " --set charge.count=0 --set 'instrumented[disk_1].diameter=%g'", dia[i]);
    ASSERT_EQ(test::run_millsim(d, "run " + kScene + " --out " + d / run + kShort + set).rc, 0);
    const nlohmann::json j = measure_json(d, d / run, "m" + std::to_string(i) + ".json", " --body disk_1");
    r_outer[i] = j["track_profile"]["r_outer_m"].get<double>();
    EXPECT_GT(r_outer[i], R - dia[i] / 2) << dia[i];
    EXPECT_LT(r_outer[i], R - dia[i] / 2 + sag) << dia[i];
  }
  EXPECT_NEAR(r_outer[0] - r_outer[1], (dia[1] - dia[0]) / 2, 0.5e-3);
}

TEST(ExportLabFeatures, GyroRangeKnownNeedsARange) {
  test::TempDir d;
  const test::CliResult r =
      test::run_millsim(d, "run " + kScene + " --out " + d / "r.h5" +
                               " -q --set simulation.duration=1.0 --set simulation.settle_time=0.2 --set measure.from=0.5"
                               " --set 'instrumented.*.gyro.saturate=0'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const test::CliResult e = test::run_millsim(d, "export-lab " + d / "r.h5" + " --gyro-range-known --out " + d / "lab");
  EXPECT_NE(e.rc, 0);
  EXPECT_NE(e.err.find("no range"), std::string::npos) << e.err;
  ASSERT_EQ(test::run_millsim(d, "export-lab " + d / "r.h5" + " --out " + d / "lab").rc, 0);
  EXPECT_FALSE(lab::import_lab(d / "lab").gyro_range);
}

}  // namespace
}  // namespace millsim::measure
