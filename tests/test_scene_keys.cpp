// No silent keys: a parameter that the selected contact models do not read is an
// error naming the key and the model that would read it; interactions can be
// set by their materials, by name of a part, or all at once.
#include <gtest/gtest.h>

#include "core/error.hpp"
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

}  // namespace
}  // namespace millsim::test
