// millsim diagnose and diagnose-blind end to end on tiny runs (the CI short form of
// docs/diagnosis.md): a lab record made with a gyro that saturates at 3 rad/s instead
// of the scene's 5.23 is diagnosed as exactly that; the report renders in headless
// Chromium with its ranking table; three blind cases run against the same library;
// a bad effects file is refused before any run.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "diagnose/blind.hpp"
#include "diagnose/effects.hpp"
#include "media/png_io.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d-generated.toml";

// Four effects, two strengths, two seeds, four base seeds: 20 runs of 8 s driven.
const char* kEffects = R"(
[library]
set = ["simulation.duration=8.0", "output.charge=\"none\""]
body = "disk_1"
levels = 2
seeds = 2
base_seeds = 4

[[effects]]
name = "reduced_torque"
doc = "scaled torque"
set = ["contact.torque=\"scaled\"", "contact.alpha={s}"]
null = 1.0
prior = [0.3, 0.8]

[[effects]]
name = "gyro_range"
doc = "the gyro saturates lower"
set = ["instrumented[disk_1].gyro.range={s}"]
null = 5.23
prior = [2.5, 3.5]
unit = "rad/s"

[[effects]]
name = "speed_error"
doc = "faster drive"
set = ["drive.speed_percent_critical={s}"]
null = 38.0
prior = [40.0, 44.0]

[[effects]]
name = "damping"
doc = "lower normal damping"
set = ["interactions.*.damping_n={s}"]
null = 0.4
prior = [0.1, 0.25]
)";

nlohmann::json read_json(const std::string& p) { return nlohmann::json::parse(read_text(p)); }

void write(const std::string& p, const std::string& s) { std::ofstream(p) << s; }

TEST(DiagnosePipeline, ASaturatingGyroIsFoundAndTheReportRenders) {
  TempDir d;
  write(d / "effects.toml", kEffects);
  // The lab: the scene with a 3 rad/s gyro, its steady part exported as a lab folder.
  // At the library's seed 1, so its motion is one the library holds: with one
  // revolution per run, another seed's motion can differ from the four base seeds'
  // beyond what they show (the blind check uses fresh seeds and 60 s runs).
  const std::string sets = " --set simulation.duration=8.0 --set output.charge='\"none\"' --set simulation.seed=1";
  auto r = run_millsim(d, "run " + kScene + " -o " + d / "lab.h5 --quiet" + sets + " --set 'instrumented[disk_1].gyro.range=3.0'");
  ASSERT_EQ(r.rc, 0) << r.err;
  r = run_millsim(d, "measure " + d / "lab.h5 --body disk_1 --json " + d / "lab-run.json");
  ASSERT_EQ(r.rc, 0) << r.err;
  const double from = read_json(d / "lab-run.json")["window_s"][0].get<double>();
  r = run_millsim(d, "export-lab " + d / "lab.h5 --body disk_1 --out " + d / "lab --from " + std::to_string(from));
  ASSERT_EQ(r.rc, 0) << r.err;

  r = run_millsim(d, "diagnose " + d / "lab --scene " + kScene + " --effects " + d / "effects.toml --out " + d / "report" +
                         " --library " + d / "lib -j 2 --confirm-seeds 2 -q");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const nlohmann::json rep = read_json(d / "report/report.json");
  EXPECT_EQ(rep["verdict"], "effect") << r.out;
  EXPECT_EQ(rep["best"], "gyro_range") << r.out;
  const auto& top = rep["ranking"][0]["strengths"][0];
  EXPECT_GT(top["value"].get<double>(), 2.5);
  EXPECT_LT(top["value"].get<double>(), 3.5);
  // The clip is the signal: the lab's gyro sits at its range far more often than the base's.
  EXPECT_GT(rep["gyro"]["lab_clip_fraction"].get<double>(), rep["gyro"]["base_clip_fraction"].get<double>() + 0.05);
  EXPECT_EQ(rep["library"]["runs"].get<int>(), 20);  // before the confirmation
  EXPECT_EQ(rep["confirmation"]["runs_done"].get<int>(), 2);
  EXPECT_LE(rep["confirmation"]["failing_after"].get<int>(), rep["confirmation"]["failing_before"].get<int>());
  EXPECT_TRUE(rep["signals"]["drive_torque"].get<bool>());

  // Headless Chromium renders the page: not blank, and the ranking table is there.
  const std::string html = "file://" + d / "report/report.html";
  const std::string chrome = "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,1600 ";
  ASSERT_EQ(std::system((chrome + "--screenshot=" + d / "shot.png " + html + " > " + d / "chrome.log 2>&1").c_str()), 0)
      << read_text(d / "chrome.log");
  const tracker::Image shot = tracker::read_png(d / "shot.png");
  ASSERT_EQ(shot.width, 1200);
  std::size_t inked = 0;
  for (int y = 0; y < shot.height; ++y)
    for (int x = 0; x < shot.width; ++x) {
      const auto* p = &shot.rgb[3 * (static_cast<std::size_t>(y) * shot.width + x)];
      inked += p[0] < 200 || p[1] < 200 || p[2] < 200;
    }
  EXPECT_GT(static_cast<double>(inked) / (shot.width * shot.height), 0.02);
  ASSERT_EQ(std::system((chrome + "--dump-dom " + html + " > " + d / "dom.html 2> " + d / "chrome.log").c_str()), 0);
  const std::string dom = read_text(d / "dom.html");
  EXPECT_NE(dom.find("id=\"ranking\""), std::string::npos);
  EXPECT_NE(dom.find("<td class=\"l\">gyro_range</td>"), std::string::npos);
  EXPECT_NE(dom.find("data:image/png;base64,"), std::string::npos);

  // Three blind cases against the same library: only their labs, three long base
  // runs (two pieces each) and the confirmations run. The long runs' settings are not
  // part of what makes the library the same.
  std::string with_long = kEffects;
  with_long.insert(with_long.find("base_seeds = 4") + 14, "\nlong_seeds = 3\nlong_duration = 17.0");
  write(d / "effects.toml", with_long);
  r = run_millsim(d, "diagnose-blind --scene " + kScene + " --effects " + d / "effects.toml --cases 3 --seed 5 --out " +
                         d / "blind --library " + d / "lib -j 2 --confirm-seeds 1 -q --lab-duration 9.5");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const nlohmann::json b = read_json(d / "blind/blind.json");
  EXPECT_EQ(b["summary"]["cases"].get<int>(), 3);
  EXPECT_EQ(b["lab_duration_s"].get<double>(), 9.5);
  // The labs ran for --lab-duration, the library for its own 8 s: the lab's window is
  // the longer, by 1.5 s.
  const nlohmann::json c0 = read_json(d / "blind/cases/case-000/report.json");
  const double ratio = c0["window_ratio_library_to_lab"].get<double>();
  EXPECT_LT(ratio, 0.95);
  EXPECT_GT(ratio, 0.5);
  // The first diagnosis's confirmations sit in the library's catalogue, not in its model.
  EXPECT_EQ(c0["library"]["runs"].get<int>(), 20);
  EXPECT_GE(c0["library"]["catalogue_runs"].get<int>(), 22);
  EXPECT_EQ(b["long_base_runs"].get<int>(), 3);
  EXPECT_EQ(c0["slow_noise"]["long_runs"].get<int>(), 3);
  EXPECT_EQ(c0["slow_noise"]["pieces"].get<int>(), 2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::filesystem::exists(d / "lib/long/pieces-" + std::to_string(4000001 + k) + ".json"));
  }
  EXPECT_NE(c0["lab_noise_from"].get<std::string>().find("slow part"), std::string::npos);
  // The long runs' run files are gone once their pieces are measured.
  EXPECT_TRUE(!std::filesystem::exists(d / "lib/long/runs") ||
              std::none_of(std::filesystem::directory_iterator(d / "lib/long/runs"), std::filesystem::directory_iterator(),
                           [](const auto& e) { return e.path().extension() == ".h5"; }));
  double total = 0;
  for (const auto& row : b["confusion"]["counts"])
    for (const auto& c : row) total += c.get<double>();
  EXPECT_EQ(total, 3);
  diagnose::BlindOptions o;
  o.cases = 3;
  o.seed = 5;
  const auto drawn = diagnose::draw_cases(diagnose::load_effects(d / "effects.toml"), o);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(b["cases"][k]["truth"], drawn[k].truth);
  EXPECT_TRUE(std::filesystem::exists(d / "blind/confusion.png"));
  EXPECT_TRUE(std::filesystem::exists(d / "blind/cases/case-000/lab/meta.toml"));
}

TEST(DiagnosePipeline, AMisspeltEffectIsRefusedBeforeAnyRun) {
  TempDir d;
  std::string bad = kEffects;
  bad.replace(bad.find("drive.speed_percent_critical"), 28, "drive.speed_percent_critcal");
  write(d / "effects.toml", bad);
  const auto r = run_millsim(d, "diagnose " + kScene + " --scene " + kScene + " --effects " + d / "effects.toml --out " +
                                    d / "report -q");
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find(d / "effects.toml: effects.speed_error at 40.0:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("speed_percent_critcal"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "report/report.json"));
  EXPECT_FALSE(std::filesystem::exists(d / "report/library/runs"));
}

}  // namespace
}  // namespace millsim::test
