// No silent keys: a parameter that the selected contact models do not read is an
// error naming the key and the model that would read it; interactions can be
// set by their materials, by name of a part, or all at once.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/error.hpp"
#include "test_io.hpp"
#include "scene/load_scene.hpp"

namespace millsim::test {
namespace {

const std::string lab2d = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";

std::string error_of(const std::vector<std::string>& sets) {
  try {
    load_scene(lab2d, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneKeys, AlphaWithTheStandardTorqueIsRefusedNamingTheModel) {
  const std::string e = error_of({"contact.alpha=0.5"});
  EXPECT_EQ(e.rfind("--set contact.alpha: read by the torque model 'scaled' only", 0), 0u) << e;
  EXPECT_NE(e.find("torque = \"standard\""), std::string::npos) << e;
  EXPECT_EQ(error_of({"contact.alpha=0.5", "contact.torque=\"scaled\""}), "");
}

TEST(SceneKeys, RollingFrictionWithoutARollingModelIsRefused) {
  const std::string e = error_of({"interactions.1.rolling_friction=0.05"});
  EXPECT_EQ(e.rfind("--set interactions.1.rolling_friction: read by the rolling models", 0), 0u) << e;
  EXPECT_NE(e.find("contact.rolling = \"none\""), std::string::npos) << e;
  EXPECT_NE(e.find("'epsd'"), std::string::npos) << e;
  // rolling_damping is epsd's alone.
  const std::string d = error_of({"contact.rolling=\"constant\"", "interactions.*.rolling_damping=0.2"});
  EXPECT_NE(d.find("rolling_damping: read by the rolling model 'epsd' only"), std::string::npos) << d;
  EXPECT_EQ(error_of({"contact.rolling=\"epsd\"", "interactions.*.rolling_damping=0.2"}), "");
}

TEST(SceneKeys, OmegaZeroBelongsToTheConstantRollingModel) {
  const std::string e = error_of({"contact.rolling=\"epsd\"", "contact.rolling_omega0=0.1"});
  EXPECT_NE(e.find("read by the rolling model 'constant' only"), std::string::npos) << e;
}

TEST(SceneKeys, InteractionsBySelectorMaterialPairOrAll) {
  const MillModel base = load_scene(lab2d);
  const MillModel one = load_scene(lab2d, {"interactions[steel,pvc].friction=0.2"});
  const MillModel all = load_scene(lab2d, {"interactions.*.friction=0.25"});
  auto mat = [&](const MillModel& m, const std::string& n) {
    for (std::size_t i = 0; i < m.materials.size(); ++i)
      if (m.materials[i] == n) return static_cast<int>(i);
    return -1;
  };
  const int pvc = mat(base, "pvc"), steel = mat(base, "steel"), plex = mat(base, "plexiglas");
  ASSERT_GE(pvc, 0);
  ASSERT_GE(steel, 0);
  ASSERT_GE(plex, 0);
  EXPECT_DOUBLE_EQ(base.pair(pvc, steel).mu, 0.35);
  EXPECT_DOUBLE_EQ(one.pair(pvc, steel).mu, 0.2);
  EXPECT_DOUBLE_EQ(one.pair(steel, pvc).mu, 0.2);
  EXPECT_DOUBLE_EQ(one.pair(pvc, pvc).mu, 0.35);
  EXPECT_DOUBLE_EQ(one.pair(pvc, plex).mu, 0.35);
  for (int a : {pvc})
    for (int b : {pvc, steel, plex}) EXPECT_DOUBLE_EQ(all.pair(a, b).mu, 0.25);
  const std::string e = error_of({"interactions[pvc,gold].friction=0.2"});
  EXPECT_EQ(e.rfind("--set interactions[pvc,gold].friction: no element 'pvc,gold'", 0), 0u) << e;
  // An error inside a selected element names the --set that put it there.
  const std::string r = error_of({"interactions[pvc,steel].friction=-1"});
  EXPECT_EQ(r.rfind("--set interactions.1.friction:", 0), 0u) << r;
}


TEST(MeasureWindow, FromOrAfterRevolutionsWithTheRampCounted) {
  const MillModel d = load_scene(lab2d);
  EXPECT_DOUBLE_EQ(d.measure_from, d.drive.ramp_time + 2.0);  // the default: spin-up + 2 s
  EXPECT_DOUBLE_EQ(load_scene(lab2d, {"measure.from=7.5"}).measure_from, 7.5);
  // lab-2d: 1 s linear ramp to omega, which turns the mill omega/(4 pi) revolutions.
  const double w = d.drive.omega, ramp_rev = w / (4 * M_PI);
  const MillModel r = load_scene(lab2d, {"measure.after_revolutions=3"});
  EXPECT_NEAR(r.measure_from, 1.0 + (3 - ramp_rev) * 2 * M_PI / w, 1e-12);
  EXPECT_NEAR(d.drive.angle_at(r.measure_from), 3 * 2 * M_PI, 1e-9) << "the drive's own angle law agrees";
  const std::string e = error_of({"measure.from=1", "measure.after_revolutions=2"});
  EXPECT_EQ(e.rfind("--set measure.after_revolutions: give either from or after_revolutions", 0), 0u) << e;
}


TEST(MeasureWindow, RunPrintsTheWindowsPowerAndMeasureWarnsOnAShortOne) {
  TempDir d;
  const std::string scene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
  const std::string run = std::string(MILLSIM_BINARY) + " run " + scene +
                          " --duration 3.5 --set simulation.settle_time=0.3 --set measure.from=2.5 --quiet --out " +
                          d / "a.h5" + " > " + d / "run.txt";
  ASSERT_EQ(std::system(run.c_str()), 0);
  const std::string out = read_text(d / "run.txt");
  EXPECT_NE(out.find("over the window 2.5..3.5 s (0.217 revolutions)"), std::string::npos) << out;
  const std::string measure = std::string(MILLSIM_BINARY) + " measure " + d / "a.h5" + " --json " + d / "m.json" +
                              " > /dev/null 2> " + d / "err.txt";
  ASSERT_EQ(std::system(measure.c_str()), 0);
  const std::string err = read_text(d / "err.txt");
  EXPECT_NE(err.find("warning: "), std::string::npos) << err;
  // The 30 Hz camera track is what measure reads: 30 samples over the last 0.97 s.
  EXPECT_NE(err.find("the window 2.5..3.47 s holds 30 samples and 0.211 revolutions"), std::string::npos) << err;
}

}  // namespace
}  // namespace millsim::test
