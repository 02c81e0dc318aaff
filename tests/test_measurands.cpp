// The measurand pipeline on series with known answers, and the measure/compare
// command line on a short run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lab/lab_import.hpp"
#include "measure/measurands.hpp"

namespace millsim::measure {
namespace {

// A body going round a circle of radius rho at angular speed W, spinning at w.
BodySeries circle(double rho, double W, double w) {
  BodySeries b;
  b.source = "synthetic";
  b.mass = 0.662;
  b.inertia = Vec3(0.0017, 0.0011, 0.0017).asDiagonal();
  b.mill_radius = 0.762;
  b.mill_speed_percent = 38;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k / 30.0;
    b.track.t.push_back(t);
    b.track.v.emplace_back(rho * std::cos(W * t), rho * std::sin(W * t), 0);
  }
  for (int k = 0; k <= 100000; ++k) {
    b.gyro.t.push_back(k / 1000.0);
    b.gyro.v.emplace_back(0, w, 0);
  }
  return b;
}

const Samples& get(const std::vector<Samples>& m, const std::string& n) {
  for (const auto& s : m)
    if (s.name == n) return s;
  throw std::runtime_error(n);
}

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / x.size();
}

TEST(Measurands, EnergiesOfAKnownMotion) {
  const double rho = 0.5, W = 1.0, w = 3.0;
  const BodySeries b = circle(rho, W, w);
  const auto m = compute_measurands(b, MeasureOptions{});
  // Forward difference over a chord: |v| = 2 rho sin(W tau / 2) / tau.
  const double tau = 1 / 30.0, v = 2 * rho * std::sin(W * tau / 2) / tau;
  EXPECT_NEAR(mean(get(m, "E_k").x), 0.5 * 0.662 * v * v, 1e-9);
  EXPECT_NEAR(mean(get(m, "E_r").x), 0.5 * 0.0011 * w * w, 1e-12);
  // E_p about the lowest shell point; over whole turns y averages to 0.
  EXPECT_NEAR(mean(get(m, "E_p").x), 0.662 * 9.81 * 0.762, 0.662 * 9.81 * rho * 0.01);
  const auto m_axis = compute_measurands(b, MeasureOptions{0, 1e300, 9.81, false});
  EXPECT_NEAR(mean(get(m_axis, "E_p").x), 0.0, 0.662 * 9.81 * rho * 0.01);
  // p = g X (N/100) N_c at each sample.
  const Samples& p = get(m, "p_W_per_kg");
  EXPECT_NEAR(p.x[0], 9.81 * rho * 0.38 * std::sqrt(9.81 / 0.762), 1e-9);
  // Steady motion: the rates average to zero.
  EXPECT_NEAR(mean(get(m, "dEp_dt").x), 0.0, 0.05);
  // The window drops what is outside it.
  const auto late = compute_measurands(b, MeasureOptions{50, 1e300, 9.81, true});
  EXPECT_EQ(get(late, "E_p").x.size(), 1501u);
}

TEST(Measurands, HandMadeLabFilesGiveKnownEnergiesTo1e9) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("millsim_handmade_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "meta.toml") << "body = \"disk\"\nmass = 0.5\ninertia = [[0.002, 0, 0], [0, 0.001, 0], [0, 0, 0.002]]\n"
                                      "mill_radius = 0.762\nmill_speed_percent = 38\nlifters = 12\ncamera_rate = 30\n";
  {
    std::ofstream g(dir / "gyro.csv");
    g << "t,wx,wy,wz\n";
    for (int k = 0; k <= 1000; ++k) g << k * 0.001 << ",1,2,0\n";  // E_r = 1/2 (0.002 + 0.004) = 0.003 J
    std::ofstream t(dir / "track.csv");
    t.precision(17);
    g.precision(17);
    t << "t,x,y\n";
    for (int k = 0; k <= 30; ++k) t << k / 30.0 << "," << 0.1 + 0.3 * k / 30.0 << "," << -0.5 + 0.4 * k / 30.0 << "\n";
  }
  const BodySeries b = lab::import_lab(dir.string());
  const auto m = compute_measurands(b, MeasureOptions{});
  const double ek = 0.5 * 0.5 * (0.3 * 0.3 + 0.4 * 0.4);  // |v| = 0.5 m/s
  for (double e : get(m, "E_k").x) EXPECT_NEAR(e, ek, 1e-9);
  for (double e : get(m, "E_r").x) EXPECT_NEAR(e, 0.003, 1e-9);
  EXPECT_NEAR(get(m, "E_p").x.front(), 0.5 * 9.81 * (-0.5 + 0.762), 1e-9);
  EXPECT_NEAR(get(m, "E_p").x.back(), 0.5 * 9.81 * (-0.1 + 0.762), 1e-9);
  EXPECT_NEAR(get(m, "dEp_dt").x.front(), 0.5 * 9.81 * 0.4, 1e-6);  // m g v_y
  EXPECT_NEAR(get(m, "p_W_per_kg").x.front(), 9.81 * 0.1 * 0.38 * std::sqrt(9.81 / 0.762), 1e-9);
  fs::remove_all(dir);
}

TEST(Measurands, MeasureAndCompareOnARun) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("millsim_measure_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bin = MILLSIM_BINARY, src = MILLSIM_SOURCE_DIR;
  const std::string run = (dir / "r.h5").string();
  ASSERT_EQ(std::system((bin + " run " + src + "/scenes/lab-2d.toml --duration 12 --quiet --out " + run + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((bin + " measure " + run + " --json " + (dir / "m.json").string() + " --plots " +
                         (dir / "p").string() + " > /dev/null").c_str()), 0);
  nlohmann::json j;
  std::ifstream(dir / "m.json") >> j;
  for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    const auto& s = j[k];
    EXPECT_LE(s["mean_ci95"][0].get<double>(), s["mean"].get<double>()) << k;
    EXPECT_GE(s["mean_ci95"][1].get<double>(), s["mean"].get<double>()) << k;
    // Correlated samples: the honest interval is wider than the independent one.
    const double w_ind = s["mean_ci95"][1].get<double>() - s["mean_ci95"][0].get<double>();
    const double w_cor = s["correlated"]["mean_ci95"][1].get<double>() - s["correlated"]["mean_ci95"][0].get<double>();
    EXPECT_GT(w_cor, w_ind) << k;
    EXPECT_LT(s["correlated"]["n_eff"].get<double>(), s["n"].get<double>()) << k;
  }
  EXPECT_GT(j["E_p"]["mean"].get<double>(), 0.0);
  // The charge's motion: the bed reaches from a toe on the falling side to a shoulder
  // on the lifted side, and turns about a point inside the mill, low on the lifted side.
  const auto& cm = j["charge_motion"];
  EXPECT_LT(cm["toe_deg"].get<double>(), 0.0);
  EXPECT_GT(cm["shoulder_deg"].get<double>(), 20.0);
  EXPECT_GT(cm["centre_of_circulation_m"][0].get<double>(), 0.0);
  EXPECT_LT(cm["centre_of_circulation_m"][1].get<double>(), 0.0);
  EXPECT_GT(j["drive_torque_spectrum"]["f_mill_Hz"].get<double>(), 0.0);
  for (const char* png : {"cdf_E_k.png", "cdf_E_r.png", "cdf_E_p.png", "map_occupancy.png", "map_E_k.png"})
    EXPECT_GT(fs::file_size(dir / "p" / png), 10000u) << png;
  // Against a published table and against itself.
  const std::string thesis = src + "/data/thesis/thesis-data.json#in_situ_2d";  // Table 4-7, in the checkout
  ASSERT_EQ(std::system((bin + " compare " + run + " " + thesis + " --json " + (dir / "c.json").string() + " > /dev/null").c_str()), 0);
  nlohmann::json c;
  std::ifstream(dir / "c.json") >> c;
  for (const char* k : {"E_p.mean", "E_p.sd", "E_k.mean", "E_k.sd", "E_r.mean", "E_r.sd", "p_W_per_kg.mean", "p_W_per_kg.sd"}) {
    ASSERT_TRUE(c.contains(k)) << k;
    EXPECT_TRUE(c[k]["overlap"].is_boolean());
  }
  EXPECT_DOUBLE_EQ(c["E_p.mean"]["b"]["value"].get<double>(), 2.3715);  // Table 4-7, as read by compare
  EXPECT_DOUBLE_EQ(c["E_r.sd"]["b"]["ci95"][1].get<double>(), 0.0161);
  ASSERT_EQ(std::system((bin + " compare " + run + " " + (dir / "m.json").string() + " --json " + (dir / "s.json").string() + " > /dev/null").c_str()), 0);
  nlohmann::json s;
  std::ifstream(dir / "s.json") >> s;
  EXPECT_TRUE(s["E_k.mean"]["overlap"].get<bool>());
  EXPECT_NEAR(s["E_k.mean"]["standardized_difference"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(s["distance.E_k"]["wasserstein"].get<double>(), 0.0, 1e-12);
  // One code path: the run exported as a lab folder measures the same, to the last digit.
  const std::string lab = (dir / "lab").string();
  ASSERT_EQ(std::system((bin + " export-lab " + run + " --out " + lab + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((bin + " measure " + lab + " --from 3 --json " + (dir / "l.json").string() + " > /dev/null").c_str()), 0);
  nlohmann::json l;
  std::ifstream(dir / "l.json") >> l;
  for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"}) {
    EXPECT_EQ(l[k]["mean"].get<double>(), j[k]["mean"].get<double>()) << k;
    EXPECT_EQ(l[k]["sd"].get<double>(), j[k]["sd"].get<double>()) << k;
    EXPECT_EQ(l[k]["correlated"]["mean_ci95"], j[k]["correlated"]["mean_ci95"]) << k;
  }
  // Bad input: a run without the body.
  EXPECT_NE(std::system((bin + " measure " + run + " --body nobody > /dev/null 2>&1").c_str()), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace millsim::measure
