// The thesis's published tables ship in the checkout (data/thesis/thesis-data.json,
// docs/thesis-data.md): every section names its tables and transcript lines, the
// numbers are those of the tables they cite (checked by hand against the thesis text,
// a few asserted here), the moment sections are what `compare` reads, and the shipped
// scenes hold the same numbers as the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "measure/measure_set.hpp"
#include "scene/load_scene.hpp"

namespace millsim::test {
namespace {

const std::string kData = std::string(MILLSIM_SOURCE_DIR) + "/data/thesis/thesis-data.json";

const nlohmann::json& data() {
  static const nlohmann::json j = [] {
    std::ifstream in(kData);
    if (!in) throw std::runtime_error(kData + ": missing (the thesis tables ship with the checkout)");
    return nlohmann::json::parse(in);
  }();
  return j;
}

double num(const nlohmann::json& j) { return j.get<double>(); }

TEST(ThesisData, TheFileIsInTheCheckoutAndEverySectionNamesItsSource) {
  ASSERT_TRUE(std::filesystem::exists(kData)) << kData;
  const auto& d = data();
  // Each source names a table, a section, an equation or a figure of the thesis.
  const std::regex cited(R"((Table|Tables) [1-6]-[0-9]+|section [1-6](\.[0-9]+)+|Eq\. [1-6]\.[0-9]+|Fig\. [1-6]-[0-9]+)");
  int sections = 0;
  for (const auto& [name, s] : d.items()) {
    if (name.front() == '_') continue;  // _about, _format_version
    ++sections;
    ASSERT_TRUE(s.is_object()) << name;
    ASSERT_TRUE(s.contains("source") && s["source"].is_string()) << name << ": no source";
    EXPECT_TRUE(std::regex_search(s["source"].get<std::string>(), cited)) << name << ": " << s["source"];
    ASSERT_TRUE(s.contains("transcript_lines") && s["transcript_lines"].is_string()) << name;
    EXPECT_TRUE(std::regex_search(s["transcript_lines"].get<std::string>(), std::regex("^[0-9]+")))
        << name << ": " << s["transcript_lines"];
  }
  EXPECT_EQ(sections, 13);
  EXPECT_EQ(d["_format_version"].get<int>(), 1);
  // The instruments' entries each name their own table too.
  for (const auto& [name, s] : d["instruments"].items()) {
    if (!s.is_object()) continue;
    EXPECT_TRUE(s.contains("source")) << "instruments." << name;
  }
}

TEST(ThesisData, CriticalSpeedsAreTable5_1) {
  const auto& c = data()["critical_speed"];
  const auto& t = c["table_5_1_percent_of_davis"];
  EXPECT_EQ(t["Davis"].get<int>(), 100);
  EXPECT_EQ(t["Rose"].get<int>(), 104);
  EXPECT_EQ(t["Watanabe"].get<int>(), 117);
  EXPECT_EQ(t["Hooke"].get<int>(), 155);
  EXPECT_EQ(c["transition_speed_percent"].get<int>(), 150);  // section 5.2
}

TEST(ThesisData, Repeatability3dErIsTable4_2) {
  const auto& rows = data()["repeatability_3d_Er"]["rows"];
  ASSERT_EQ(rows.size(), 4u);
  std::map<std::pair<int, int>, std::pair<double, double>> t;
  for (const auto& r : rows)
    t[{r["year"].get<int>(), r["speed_percent"].get<int>()}] = {num(r["Er_mean_J"]), num(r["Er_sd_J"])};
  EXPECT_DOUBLE_EQ(t.at({2006, 60}).first, 0.0430);
  EXPECT_DOUBLE_EQ(t.at({2006, 60}).second, 0.0304);
  EXPECT_DOUBLE_EQ(t.at({2007, 60}).first, 0.0438);
  EXPECT_DOUBLE_EQ(t.at({2007, 60}).second, 0.0305);
  EXPECT_DOUBLE_EQ(t.at({2006, 70}).first, 0.0533);
  EXPECT_DOUBLE_EQ(t.at({2007, 70}).first, 0.0548);
  EXPECT_DOUBLE_EQ(t.at({2007, 70}).second, 0.0326);
  // The aluminium ball at 60 % critical: 0.043-0.044 J in both years.
  for (int y : {2006, 2007}) {
    EXPECT_GE(t.at({y, 60}).first, 0.043);
    EXPECT_LE(t.at({y, 60}).first, 0.044);
  }
}

TEST(ThesisData, InSitu2dIsTables4_7_4_4_5_2) {
  const auto& s = data()["in_situ_2d"];
  EXPECT_DOUBLE_EQ(num(s["E_p"]["mean"]), 2.3715);
  EXPECT_DOUBLE_EQ(num(s["E_p"]["mean_ci95"][0]), 2.3103);
  EXPECT_DOUBLE_EQ(num(s["E_p"]["mean_ci95"][1]), 2.4326);
  EXPECT_DOUBLE_EQ(num(s["E_p"]["sd"]), 1.5322);
  EXPECT_DOUBLE_EQ(num(s["E_k"]["mean"]), 0.1510);
  EXPECT_DOUBLE_EQ(num(s["E_k"]["sd_ci95"][0]), 0.2018);
  EXPECT_DOUBLE_EQ(num(s["E_k"]["sd_ci95"][1]), 0.2135);
  EXPECT_DOUBLE_EQ(num(s["E_r"]["mean"]), 0.0165);
  EXPECT_DOUBLE_EQ(num(s["E_r"]["mean_ci95"][1]), 0.0183);  // as printed (see the section's notes)
  EXPECT_DOUBLE_EQ(num(s["E_r"]["sd"]), 0.0157);
  EXPECT_DOUBLE_EQ(num(s["p_W_per_kg"]["mean"]), 3.365);
  EXPECT_DOUBLE_EQ(num(s["p_W_per_kg"]["sd"]), 4.099);
  EXPECT_DOUBLE_EQ(num(s["p_W_per_kg"]["sd_ci95"][1]), 4.206);
  // Table 5-2.
  EXPECT_DOUBLE_EQ(num(s["skewness"]["E_r"]), 0.997);
  EXPECT_DOUBLE_EQ(num(s["skewness"]["E_k"]), 10.637);
  EXPECT_DOUBLE_EQ(num(s["skewness"]["E_p"]), 0.3048);
  // Table 4-4.
  EXPECT_DOUBLE_EQ(num(s["rates_W"]["dEk_dt"]["mean"]), 0.0841);
  EXPECT_DOUBLE_EQ(num(s["rates_W"]["dEk_dt"]["sd"]), 16.9754);
  EXPECT_DOUBLE_EQ(num(s["rates_W"]["dEr_dt"]["mean"]), -7.2605e-5);
  EXPECT_DOUBLE_EQ(num(s["rates_W"]["dEp_dt"]["sd_ci95"][1]), 4.5683);
}

TEST(ThesisData, CorsimInitialAndBestFitAreTables4_5_4_8_4_10_4_11) {
  const auto& i = data()["corsim_initial_2d"];
  EXPECT_DOUBLE_EQ(num(i["parameters"]["friction"]), 0.35);  // Table 4-5
  EXPECT_DOUBLE_EQ(num(i["parameters"]["normal_damping_ratio"]), 0.4);
  EXPECT_DOUBLE_EQ(num(i["parameters"]["shear_damping_ratio"]), 0.4);
  EXPECT_DOUBLE_EQ(num(i["parameters"]["normal_stiffness_N_m"]), 1e4);
  EXPECT_DOUBLE_EQ(num(i["parameters"]["shear_stiffness_N_m"]), 1e4);
  EXPECT_DOUBLE_EQ(num(i["E_p"]["mean"]), 2.1173);  // Table 4-8
  EXPECT_DOUBLE_EQ(num(i["E_k"]["sd_ci95"][1]), 0.19562);
  EXPECT_DOUBLE_EQ(num(i["E_r"]["mean_ci95"][0]), 0.019052);
  EXPECT_DOUBLE_EQ(num(i["p_W_per_kg"]["sd"]), 4.631);
  EXPECT_DOUBLE_EQ(num(i["rates_W"]["dEp_dt"]["sd"]), 2.4957);  // Table 4-6
  const auto& b = data()["corsim_best_fit_2d"];
  EXPECT_DOUBLE_EQ(num(b["parameters"]["friction"]), 0.5);  // Table 4-10
  EXPECT_DOUBLE_EQ(num(b["parameters"]["normal_damping_ratio"]), 0.3);
  EXPECT_DOUBLE_EQ(num(b["parameters"]["shear_damping_ratio"]), 0.4);
  EXPECT_DOUBLE_EQ(num(b["parameters"]["normal_stiffness_N_m"]), 1e4);
  EXPECT_DOUBLE_EQ(num(b["parameters"]["shear_stiffness_N_m"]), 2e4);
  EXPECT_DOUBLE_EQ(num(b["E_p"]["mean"]), 2.5202);  // Table 4-11
  EXPECT_DOUBLE_EQ(num(b["E_r"]["mean_ci95"][0]), 0.01827);
  EXPECT_DOUBLE_EQ(num(b["E_r"]["mean_ci95"][1]), 0.02193);
  EXPECT_DOUBLE_EQ(num(b["p_W_per_kg"]["sd"]), 4.3367);
  const auto& w = data()["corsim_sweep_2d"];  // Table 4-9, section 5.1
  EXPECT_DOUBLE_EQ(num(w["ranges"]["friction"][1]), 0.5);
  EXPECT_DOUBLE_EQ(num(w["ranges"]["normal_stiffness_N_m"][0]), 5000);
  EXPECT_DOUBLE_EQ(num(w["ranges"]["shear_stiffness_N_m"][1]), 25000);
  EXPECT_EQ(w["model_order"].get<int>(), 8);
}

TEST(ThesisData, InstrumentsAndChargesAreTables3_1_to_3_7_4_1_4_3) {
  const auto& d = data();
  const auto& disk = d["instruments"]["instrumented_disk"];  // Table 3-1
  EXPECT_DOUBLE_EQ(num(disk["mass_kg"]), 0.66223);
  EXPECT_DOUBLE_EQ(num(disk["inertia_kgm2"][1][1]), 0.001114);
  EXPECT_DOUBLE_EQ(num(disk["inertia_kgm2"][0][1]), -0.000002);
  const auto& al = d["instruments"]["aluminium_ball"];  // Table 3-2
  EXPECT_DOUBLE_EQ(num(al["mass_kg"]), 1.1708);
  EXPECT_DOUBLE_EQ(num(al["inertia_kgm2"][2][2]), 0.001387);
  EXPECT_DOUBLE_EQ(num(d["instruments"]["delrin_ball"]["mass_kg"]), 0.6872);  // Table 3-4
  EXPECT_DOUBLE_EQ(num(d["instruments"]["gyro"]["noise_sd_rad_s"]), 0.0989);   // Table 4-1
  EXPECT_DOUBLE_EQ(num(d["instruments"]["gyro"]["range_rad_s"]), 5.23);        // section 4.1.1
  EXPECT_EQ(d["instruments"]["camera"]["frame_rate_hz"].get<int>(), 30);       // section 3.2.4
  EXPECT_DOUBLE_EQ(num(d["charge_3d"]["diameter_m"]), 0.0506);  // Table 3-6
  EXPECT_DOUBLE_EQ(num(d["charge_3d"]["mass_kg"]), 0.0438);
  EXPECT_DOUBLE_EQ(num(d["charge_3d"]["inertia_kgm2_diag"]), 1.1e-5);
  EXPECT_DOUBLE_EQ(num(d["charge_2d"]["mass_kg"]), 0.4843);  // Table 3-7 (measured)
  EXPECT_DOUBLE_EQ(num(d["charge_2d"]["mass_calculated_kg"]), 0.47792);
  EXPECT_DOUBLE_EQ(num(d["charge_2d"]["inertia_kgm2"][1][1]), 0.000937);
  EXPECT_EQ(d["charge_2d"]["count"].get<int>(), 37);  // Table 4-3
  EXPECT_EQ(d["charge_2d"]["speed_percent_critical"].get<int>(), 38);
  EXPECT_EQ(d["charge_2d"]["lifter_angle_deg"].get<int>(), 75);
  EXPECT_DOUBLE_EQ(num(d["lab_mill"]["inner_diameter_m"]), 1.524);  // section 3.3
  EXPECT_DOUBLE_EQ(num(d["lab_mill"]["length_2d_insert_m"]), 0.1016);
}

// Every published moment table is well formed and is what `compare` reads,
// extra fields (source, notes, ...) and all.
TEST(ThesisData, MomentSectionsLoadAsCompareInputs) {
  int tables = 0;
  for (const auto& [name, s] : data().items()) {
    if (!s.is_object() || !s.contains("E_p") || !s["E_p"].is_object()) continue;  // measurands: E_p's definition
    ++tables;
    for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"}) {
      const auto& m = s[k];
      EXPECT_LT(num(m["mean_ci95"][0]), num(m["mean"])) << name << "." << k;
      EXPECT_GT(num(m["mean_ci95"][1]), num(m["mean"])) << name << "." << k;
      EXPECT_LT(num(m["sd_ci95"][0]), num(m["sd"])) << name << "." << k;
      EXPECT_GT(num(m["sd_ci95"][1]), num(m["sd"])) << name << "." << k;
    }
    const auto set = measure::load_measure_set(kData + "#" + name, {});
    EXPECT_DOUBLE_EQ(set.summary["E_p"]["mean"].get<double>(), num(s["E_p"]["mean"])) << name;
    EXPECT_EQ(set.summary["source"], s["source"]) << name;
  }
  EXPECT_EQ(tables, 3);  // Tables 4-7, 4-8, 4-11
  EXPECT_THROW(measure::load_measure_set(kData + "#critical_speed", {}), InputError);
  EXPECT_THROW(measure::load_measure_set(kData + "#no_such_table", {}), InputError);
}

TEST(ThesisData, ShippedScenesHoldTheseNumbers) {
  const auto& d = data();
  const std::string scenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes/";
  const double R = num(d["lab_mill"]["inner_diameter_m"]) / 2;
  const MillModel m2 = load_scene(scenes + "lab-2d.toml");
  EXPECT_DOUBLE_EQ(m2.mill_radius, R);
  EXPECT_DOUBLE_EQ(m2.mill_length, num(d["lab_mill"]["length_2d_insert_m"]));
  EXPECT_EQ(m2.charge_count, d["charge_2d"]["count"].get<int>());
  EXPECT_NEAR(m2.drive.omega, d["charge_2d"]["speed_percent_critical"].get<int>() / 100.0 * std::sqrt(9.81 / R), 1e-12);
  const BodyModel& c = m2.bodies[0];
  EXPECT_DOUBLE_EQ(2 * c.radius, num(d["charge_2d"]["diameter_m"]));
  EXPECT_DOUBLE_EQ(c.length, num(d["charge_2d"]["length_m"]));
  EXPECT_DOUBLE_EQ(c.mass, num(d["charge_2d"]["mass_kg"]));
  const BodyModel& disk = m2.bodies[37];
  EXPECT_DOUBLE_EQ(disk.mass, num(d["instruments"]["instrumented_disk"]["mass_kg"]));
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(c.inertia(r, k), num(d["charge_2d"]["inertia_kgm2"][r][k])) << r << k;
      EXPECT_DOUBLE_EQ(disk.inertia(r, k), num(d["instruments"]["instrumented_disk"]["inertia_kgm2"][r][k])) << r << k;
    }
  const auto& p0 = d["corsim_initial_2d"]["parameters"];
  const PairParams& p = m2.pair(c.material, c.material);
  EXPECT_DOUBLE_EQ(p.kn, num(p0["normal_stiffness_N_m"]));
  EXPECT_DOUBLE_EQ(p.kt, num(p0["shear_stiffness_N_m"]));
  EXPECT_DOUBLE_EQ(p.zeta_n, num(p0["normal_damping_ratio"]));
  EXPECT_DOUBLE_EQ(p.zeta_t, num(p0["shear_damping_ratio"]));
  EXPECT_DOUBLE_EQ(p.mu, num(p0["friction"]));
  ASSERT_FALSE(m2.instruments.empty());
  EXPECT_DOUBLE_EQ(m2.instruments[0].gyro->noise_sd, num(d["instruments"]["gyro"]["noise_sd_rad_s"]));
  EXPECT_DOUBLE_EQ(m2.instruments[0].gyro->range, num(d["instruments"]["gyro"]["range_rad_s"]));

  const MillModel m3 = load_scene(scenes + "lab-3d.toml");
  EXPECT_DOUBLE_EQ(m3.mill_radius, R);
  EXPECT_DOUBLE_EQ(m3.mill_length, num(d["lab_mill"]["length_3d_m"]));
  EXPECT_NEAR(m3.drive.omega, 0.60 * std::sqrt(9.81 / R), 1e-12);  // Table 4-2's 60 % rows
  EXPECT_DOUBLE_EQ(2 * m3.bodies[0].radius, num(d["charge_3d"]["diameter_m"]));
  EXPECT_DOUBLE_EQ(m3.bodies[0].mass, num(d["charge_3d"]["mass_kg"]));
  EXPECT_DOUBLE_EQ(m3.bodies[0].inertia(1, 1), num(d["charge_3d"]["inertia_kgm2_diag"]));
  const BodyModel& al = m3.bodies.back();
  ASSERT_EQ(al.name, "aluminium_ball");
  EXPECT_DOUBLE_EQ(al.mass, num(d["instruments"]["aluminium_ball"]["mass_kg"]));
  EXPECT_DOUBLE_EQ(2 * al.radius, num(d["instruments"]["aluminium_ball"]["diameter_m"]));
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(al.inertia(r, k), num(d["instruments"]["aluminium_ball"]["inertia_kgm2"][r][k])) << r << k;
}

}  // namespace
}  // namespace millsim::test
