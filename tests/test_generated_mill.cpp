// Mill parts generated from the scene ([[mill.parts]] generate = "...", [mill.profile])
// instead of read from STL: the shipped profile reproduces assets/lab-mill-2d, --set
// reshapes the lifters, and every wrong or idle key is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "dynamics/initial_state.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes/";
const std::string kGenerated = kScenes + "lab-2d-generated.toml";

// Largest distance between matching corners, triangle by triangle: the STL loader
// joins equal corners, so vertex indices differ while triangle order does not.
double max_corner_error(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.triangles.size() != b.triangles.size()) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (std::size_t t = 0; t < a.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, (a.vertices[a.triangles[t][c]] - b.vertices[b.triangles[t][c]]).norm());
  return worst;
}

// Corner coordinates that differ from the STL's once rounded to its float32.
int float32_mismatches(const TriangleMesh& generated, const TriangleMesh& stl) {
  int n = 0;
  for (std::size_t t = 0; t < generated.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        n += static_cast<double>(static_cast<float>(generated.vertices[generated.triangles[t][c]][k])) !=
             stl.vertices[stl.triangles[t][c]][k];
  return n;
}

double min_axis_distance(const TriangleMesh& m) {
  double r = std::numeric_limits<double>::infinity();
  for (const Vec3& v : m.vertices) r = std::min(r, std::hypot(v.x(), v.y()));
  return r;
}

const MeshPart& part(const MillModel& m, const std::string& name) {
  for (const auto& p : m.parts)
    if (p.name == name) return p;
  throw std::runtime_error("no part " + name);
}

// The generated scene's text with one line taken out (for what --set cannot remove).
std::string generated_without(const std::string& line) {
  std::string text = read_text(kGenerated);
  const auto at = text.find(line);
  EXPECT_NE(at, std::string::npos) << line;
  if (at != std::string::npos) text.erase(at, line.size());
  return text;
}

std::string load_error(const std::string& path, const std::vector<std::string>& sets) {
  return error_of([&] { load_scene(path, sets); });
}

TEST(GeneratedMill, Lab2dProfileReproducesTheStlAssets) {
  const MillModel gen = load_scene(kGenerated);
  const MillModel stl = load_scene(kScenes + "lab-2d.toml");
  ASSERT_EQ(gen.parts.size(), 3u);
  for (const char* name : {"shell", "back", "front"}) {
    const double err = max_corner_error(part(gen, name).mesh, part(stl, name).mesh);
    EXPECT_LT(err, 1e-6) << name << ": m (float32 STL)";
    // Closer than a tolerance: the asset is this profile's mesh written as float32.
    EXPECT_EQ(float32_mismatches(part(gen, name).mesh, part(stl, name).mesh), 0) << name;
    EXPECT_EQ(part(gen, name).material, part(stl, name).material) << name;
    std::ostringstream e;
    e << err;
    RecordProperty(std::string(name) + "_max_error_m", e.str());
  }
  EXPECT_EQ(part(gen, "shell").mesh.triangles.size(), 2u * 360 + 4u * 12);
  EXPECT_EQ(gen.lifters, stl.lifters);
  // lab-3d's assets are the generator's defaults at the full length.
  const MillModel gen3 =
      load_scene(kGenerated, {"mill.length=0.3048", "mill.profile.lifter_height=0.04", "mill.profile.lifter_angle_deg=0"});
  const MillModel stl3 = load_scene(kScenes + "lab-3d.toml");
  for (const char* name : {"shell", "back", "front"}) {
    EXPECT_LT(max_corner_error(part(gen3, name).mesh, part(stl3, name).mesh), 1e-6) << name;
    EXPECT_EQ(float32_mismatches(part(gen3, name).mesh, part(stl3, name).mesh), 0) << name;
  }
}

// The resolved scene without its [mill] table (top-level tables start a line, sub-tables are indented).
std::string without_mill(const std::string& resolved) {
  const auto from = resolved.find("[mill]\n");
  if (from == std::string::npos) return resolved;
  const auto to = resolved.find("\n[", from);
  return resolved.substr(0, from) + (to == std::string::npos ? "" : resolved.substr(to + 1));
}

TEST(GeneratedMill, OutsideTheMillItIsLab2d) {
  const std::string gen = without_mill(load_scene(kGenerated).resolved_scene);
  EXPECT_EQ(gen, without_mill(load_scene(kScenes + "lab-2d.toml").resolved_scene))
      << "scenes/lab-2d-generated.toml has drifted from lab-2d.toml";
  EXPECT_EQ(gen.find("[mill"), std::string::npos);
}

TEST(GeneratedMill, ResolvedSceneRebuildsTheSameMesh) {
  // A run file's scene attribute must re-run the run: the defaults of [mill.profile] are in it.
  const MillModel m = load_scene_text(generated_without("lifter_base = 0.16     # m, arc length between the feet\n"),
                                      "gen.toml", kScenes);
  EXPECT_NE(m.resolved_scene.find("lifter_base = 0.16"), std::string::npos);
  const MillModel again = load_scene_text(m.resolved_scene, "resolved.toml", kScenes);
  for (std::size_t p = 0; p < m.parts.size(); ++p)
    EXPECT_EQ(max_corner_error(m.parts[p].mesh, again.parts[p].mesh), 0.0) << p;
}

TEST(GeneratedMill, SetLifterHeightMovesTheInnermostRadius) {
  const double R = 0.762;
  // 0.03 m is too deep for a 75 deg face (it reaches R(1 - sin 75 deg) = 0.026 m), so open it up.
  const MillModel m = load_scene(kGenerated, {"mill.profile.lifter_height=0.03", "mill.profile.lifter_angle_deg=30"});
  EXPECT_NEAR(min_axis_distance(part(m, "shell").mesh), R - 0.03, 1e-12);
  EXPECT_NEAR(min_axis_distance(load_scene(kGenerated).parts[0].mesh), R - 0.02, 1e-12);
  const std::string e = load_error(kGenerated, {"mill.profile.lifter_height=0.03"});
  // The angle is what cannot be, and it is in the file, not in the --set.
  EXPECT_EQ(e.rfind(kGenerated + ": mill.profile.lifter_angle_deg: ", 0), 0u) << e;
  EXPECT_NE(e.find("never reaches"), std::string::npos) << e;
  EXPECT_NE(e.find("mill.radius - lifter_height"), std::string::npos) << e;

  const MillModel smooth = load_scene(kGenerated, {"mill.lifters=0"});
  EXPECT_EQ(part(smooth, "shell").mesh.triangles.size(), 2u * 360);
  EXPECT_NEAR(min_axis_distance(part(smooth, "shell").mesh), R, 1e-12);
}

TEST(GeneratedMill, SetCreatesTheProfileTableWhenTheFileHasNone) {
  std::string text = read_text(kGenerated);
  const auto from = text.find("\n[mill.profile]"), to = text.find("\n[[mill.parts]]");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.erase(from, to - from);
  const MillModel defaults = load_scene_text(text, "gen.toml", kScenes, {"mill.profile.lifter_height=0.015"});
  EXPECT_NEAR(min_axis_distance(part(defaults, "shell").mesh), 0.762 - 0.015, 1e-12);
  // With no table and no --set, the generator's defaults (0.04 m radial lifters).
  EXPECT_NEAR(min_axis_distance(load_scene_text(text, "gen.toml", kScenes).parts[0].mesh), 0.762 - 0.04, 1e-12);
}

TEST(GeneratedMill, WrongPartsAndIdleProfileKeysAreRefusedByKey) {
  const std::string lab2d = kScenes + "lab-2d.toml";
  const std::string both = load_error(kGenerated, {"mill.parts[back].mesh=\"../assets/lab-mill-2d/back.stl\""});
  EXPECT_EQ(both, kGenerated + ": mill.parts.1.generate: give either mesh or generate, not both") << both;

  const std::string neither =
      error_of([] { load_scene_text(generated_without("generate = \"back\"\n"), "gen.toml", kScenes); });
  EXPECT_EQ(neither.rfind("gen.toml: mill.parts.1.mesh: missing (give a mesh file, or generate =", 0), 0u) << neither;

  const std::string unknown = load_error(kGenerated, {"mill.parts[front].generate=\"lid\""});
  EXPECT_EQ(unknown, "--set mill.parts.2.generate: must be \"shell\", \"back\" or \"front\" (got \"lid\")") << unknown;

  const std::string negative = load_error(kGenerated, {"mill.profile.lifter_height=-0.01"});
  EXPECT_EQ(negative.rfind("--set mill.profile.lifter_height: ", 0), 0u) << negative;
  EXPECT_NE(negative.find("positive"), std::string::npos) << negative;
  const std::string base = load_error(kGenerated, {"mill.profile.lifter_base=1.0"});  // 12 m of lifters on 4.8 m
  EXPECT_EQ(base.rfind("--set mill.profile.lifter_base: ", 0), 0u) << base;
  const std::string segments = load_error(kGenerated, {"mill.profile.segments=8"});
  EXPECT_EQ(segments.rfind("--set mill.profile.segments: ", 0), 0u) << segments;
  const std::string typo = load_error(kGenerated, {"mill.profile.lifter_hight=0.03"});
  EXPECT_EQ(typo, "--set mill.profile.lifter_hight: unknown key") << typo;

  const std::string idle = load_error(lab2d, {"mill.profile.lifter_height=0.03"});
  EXPECT_EQ(idle.rfind("--set mill.profile.lifter_height: has no effect", 0), 0u) << idle;
  EXPECT_EQ(load_error(lab2d, {"mill.profile.lifter_hight=0.03"}), "--set mill.profile.lifter_hight: unknown key");
  const std::string in_file =
      error_of([&] { load_scene_text(read_text(lab2d) + "\n[mill.profile]\nsegments = 90\n", "x.toml", kScenes); });
  EXPECT_EQ(in_file.rfind("x.toml: mill.profile.segments: has no effect", 0), 0u) << in_file;

  const std::string radius = load_error(kGenerated, {"mill.radius=0"});
  EXPECT_EQ(radius.rfind("--set mill.radius: must be > 0 for a generated part (mill.parts.0.generate)", 0), 0u)
      << radius;
  // The generated mill is in the mill frame already; a file-frame key would do nothing.
  const std::string axis = load_error(kGenerated, {"mill.axis=\"x\""});
  EXPECT_EQ(axis.rfind("--set mill.axis: has no effect", 0), 0u) << axis;
}

struct Contained final : RunObserver {
  double worst_radial = -1e9, worst_axial = -1e9;  // m, > 0 means outside
  int samples = 0;
  void on_output(const MillModel& m, const MillState& s, const IntervalMeans&) override {
    ++samples;
    for (int i = 0; i < m.body_count(); ++i) {
      const Vec3& x = s.x[i];
      worst_radial = std::max(worst_radial, std::hypot(x.x(), x.y()) + m.bodies[i].radius - m.mill_radius);
      worst_axial = std::max(worst_axial, std::max(-x.z(), x.z() - m.mill_length));  // centres between the walls
    }
  }
  void on_instrumented(const MillModel&, const MillState&) override {}
};

TEST(GeneratedMill, ShortRunStaysContainedLikeTheStlScene) {
  // The STL holds the generator's corners rounded to float32 (up to 4e-8 m off), so
  // the two runs part at round-off and their end positions cannot be compared; both
  // must run and hold the charge.
  for (const std::string& scene : {kGenerated, kScenes + "lab-2d.toml"}) {
    const MillModel m = load_scene(scene, {"simulation.duration=0.5", "output.rate=50"});
    MillState s = initial_state(m);
    Workspace ws(m);
    Contained c;
    const RunResult r = run_simulation(m, s, ws, &c, RunControl{});
    EXPECT_EQ(r.failed, "") << scene;
    EXPECT_GT(c.samples, 20) << scene;
    EXPECT_LT(c.worst_radial, 0.01) << scene << ": m beyond the shell";
    EXPECT_LT(c.worst_axial, 0.0) << scene << ": a centre beyond an end wall";
  }
}

}  // namespace
}  // namespace millsim::test
