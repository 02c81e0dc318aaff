// millsim calibrate: a target made by millsim itself at known parameters is met
// within its intervals by a 40-run search, which goes where the target is met; a
// calibration grown in two steps is the one made in one; bad calibrations are
// refused (docs/calibration.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sweep/scene_hash.hpp"
#include "test_catalogue.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";

std::string plan(const std::string& sets, int start_points) {
  return "scene = \"" + kScene + "\"\nset = [" + sets + "]\nseeds = 1\n" +
         "[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.1, 0.5]\n"
         "[[factors]]\nkey = \"interactions.*.damping_n\"\nrange = [0.1, 0.6]\n"
         "[[factors]]\nkey = \"interactions.*.kn\"\nrange = [5000.0, 25000.0]\nscale = \"log\"\n"
         "[design]\nkind = \"sobol\"\npoints = " + std::to_string(start_points) + "\n[measure]\nbody = \"disk_1\"\n";
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

// Each run's point, seed, status and its measure JSON by hash (a readable failure).
std::vector<std::string> catalogue_rows(const std::string& db) {
  std::vector<std::string> out;
  for (const std::string& r : query_rows(db, "SELECT r.run, p.vals, r.seed, r.status, r.measure FROM runs r JOIN points p "
                                             "USING(point) ORDER BY run")) {
    const auto cut = r.rfind('|', r.size() - 2);
    out.push_back(r.substr(0, cut + 1) + sweep::fnv1a_hex(r.substr(cut + 1, r.size() - cut - 2)) + "|");
  }
  return out;
}

// 20 s driven (about 4 revolutions measured) per run: short enough for CI, long enough
// that most runs of a space-filling start miss the target somewhere.
const std::string kSets = "\"simulation.duration=20.0\", \"simulation.settle_time=0.5\", \"measure.from=2.0\"";

TEST(Calibrate, MeetsATargetMadeAtKnownParametersWithin40Runs) {
  TempDir d;
  // The target: friction 0.3, damping ratio 0.25, kn 1.5e4, seed 101 (the search runs seed 1).
  const CliResult t = run_millsim(
      d, "run " + kScene + " --out " + d / "target.h5" +
             " -q --set simulation.duration=20.0 --set simulation.settle_time=0.5 --set measure.from=2.0"
             " --set 'interactions.*.friction=0.3' --set 'interactions.*.damping_n=0.25'"
             " --set 'interactions.*.kn=15000' --seed 101");
  ASSERT_EQ(t.rc, 0) << t.err;
  ASSERT_EQ(run_millsim(d, "measure " + d / "target.h5" + " --body disk_1 --json " + d / "target.json").rc, 0);
  std::ofstream(d / "cal.toml") << plan(kSets, 12);
  const CliResult c = run_millsim(d, "calibrate " + d / "cal.toml" + " --target " + d / "target.json" +
                                         " --budget 40 --out " + d / "cal -j2 -q");
  ASSERT_EQ(c.rc, 0) << c.err;
  const nlohmann::json j = read_json(d / "cal/calibration.json");
  EXPECT_EQ(j["runs"].get<int>(), 40);
  const nlohmann::json& best = j["best"][0];
  std::printf("best: %s objective %.4g\n", best["factors"].dump().c_str(), best["objective"].get<double>());
  // Met within the target's intervals: every moment overlaps.
  EXPECT_EQ(best["model_order"].get<int>(), 8);
  EXPECT_EQ(best["overlaps"].get<int>(), 8);
  // The seed-to-seed spread came from the four replicates at the first point.
  EXPECT_EQ(j["seed_to_seed"]["dof"].get<int>(), 3);
  // The search goes where the target is met: its proposed runs meet all eight moments
  // more often than the space-filling start's (13 of 25 against 2 of 15 when written;
  // 5 of 25 against 2 of 15 since the neighbour list reordered the contacts' sums, a
  // different chaotic realization of every run: the factor is not a property of the search).
  auto fraction = [&](const std::string& origin) {
    return std::stod(query_rows(d / "cal/catalogue.sqlite", "SELECT avg(r.model_order = 8) FROM runs r JOIN points p "
                                                            "USING(point) WHERE p.origin = '" + origin + "'").front());
  };
  const double start = fraction("design"), proposed = fraction("proposed");
  std::printf("runs meeting all eight moments: start %.2f, proposed %.2f\n", start, proposed);
  EXPECT_GT(proposed, start);
  EXPECT_TRUE(std::filesystem::exists(d / "cal/calibration/model_order.png"));
}

TEST(Calibrate, GrownInTwoStepsIsTheCalibrationMadeInOne) {
  TempDir d;
  const std::string sets = "\"simulation.duration=1.0\", \"simulation.settle_time=0.3\", \"measure.from=0.5\"";
  std::ofstream(d / "cal.toml") << plan(sets, 4);
  const std::string target = std::string(MILLSIM_SOURCE_DIR) + "/data/thesis/thesis-data.json#in_situ_2d";
  // 4 start runs and one more seed at the first point, then batches of two (two slots):
  // budget 7 stops after one batch, budget 9 after two, so the second step must add
  // exactly the batch the uninterrupted calibration added.
  const std::string common = "calibrate " + d / "cal.toml" + " --target " + target + " -j2 -q --replicates 2";
  ASSERT_EQ(run_millsim(d, common + " --budget 9 --out " + d / "one").rc, 0);
  ASSERT_EQ(run_millsim(d, common + " --budget 7 --out " + d / "two").rc, 0);
  const CliResult more = run_millsim(d, common + " --budget 9 --out " + d / "two");
  ASSERT_EQ(more.rc, 0) << more.err;
  const auto a = catalogue_rows(d / "one/catalogue.sqlite"), b = catalogue_rows(d / "two/catalogue.sqlite");
  EXPECT_EQ(a.size(), 9u);
  EXPECT_EQ(a, b);
}

TEST(Calibrate, RefusesWhatItCannotSearch) {
  TempDir d;
  const std::string target = std::string(MILLSIM_SOURCE_DIR) + "/data/thesis/thesis-data.json#in_situ_2d";
  std::ofstream(d / "list.toml") << "scene = \"" + kScene + "\"\n[[factors]]\nkey = \"contact.torque\"\nvalues = [\"standard\", \"scaled\"]\n"
                                    "[design]\nkind = \"sobol\"\npoints = 2\n";
  CliResult r = run_millsim(d, "calibrate " + d / "list.toml" + " --target " + target + " --budget 10 --out " + d / "o");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("factors.0: calibrate searches ranges"), std::string::npos) << r.err;
  std::ofstream(d / "big.toml") << plan("", 12);
  r = run_millsim(d, "calibrate " + d / "big.toml" + " --target " + target + " --budget 10 --out " + d / "o2");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("exceeds --budget 10"), std::string::npos) << r.err;
  r = run_millsim(d, "calibrate " + d / "big.toml" + " --budget 20 --out " + d / "o3");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("calibrate needs --target"), std::string::npos) << r.err;
  r = run_millsim(d, "calibrate " + d / "big.toml" + " --target " + target + "_nope --budget 20 --out " + d / "o4");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("measure.target"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "o4/catalogue.sqlite"));
}

}  // namespace
}  // namespace millsim::test
