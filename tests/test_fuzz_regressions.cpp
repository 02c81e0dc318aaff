// Regression tests for what fuzzing the input readers found (docs/fuzzing.md, issue 14).
// Each input is also kept in tests/fuzz/corpus/<target>/regress-*, which ctest replays
// (fuzz_replay.<target>); here the exact refusal or behaviour is asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geometry/lifter_mill.hpp"
#include "scene/load_scene.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes/";

// charge.fill_fraction derives the body count; it had no limit, unlike charge.count.
// A diameter of 0.1 mm in lab-3d asked for 1.9e11 bodies: converted to int it wrapped
// (std::length_error from the vector, or an allocation of hundreds of GB), and at 1e-20 m the
// lround overflowed to a charge of 0 bodies, accepted without a word.
// Corpus: scene/regress-fill-fraction-count-overflow, regress-fill-fraction-count-lround.
TEST(FuzzRegression, FillFractionCountAboveTheLimitIsRefused) {
  const std::string scene = kScenes + "lab-3d.toml";
  EXPECT_EQ(error_of([&] { load_scene(scene, {"charge.diameter=1e-4"}); }),
            scene + ": charge.fill_fraction: gives 1.91e+11 bodies of this size, more than 100,000,000 "
                    "(check charge.diameter)");
  EXPECT_EQ(error_of([&] { load_scene(scene, {"charge.diameter=1e-20"}); }),
            scene + ": charge.fill_fraction: gives 1.91e+59 bodies of this size, more than 100,000,000 "
                    "(check charge.diameter)");
  // Planar: the count is of the cross-section's area (at the scene's packing = 0.6).
  EXPECT_EQ(error_of([&] { load_scene(scene, {"charge.diameter=1e-5", "simulation.planar=true"}); }),
            scene + ": charge.fill_fraction: gives 4.18e+09 bodies of this size, more than 100,000,000 "
                    "(check charge.diameter)");
  // The scene itself is unchanged.
  EXPECT_EQ(load_scene(scene).charge_count, 1475);
}

// mill.lifters was cast to int unchecked: 4294967308 read as 12, and 1e7 generated
// lifters (each 4 triangles, tested against the enclosure rays) took minutes and
// gigabytes. Corpus: scene/regress-lifters-wrap, regress-lifters-1e7.
TEST(FuzzRegression, LiftersAboveTheLimitAreRefusedBeforeTheIntCast) {
  const std::string generated = kScenes + "lab-2d-generated.toml";
  EXPECT_EQ(error_of([&] { load_scene(generated, {"mill.lifters=4294967308"}); }),
            "--set mill.lifters: must be at most 100000 (got 4294967308)");
  EXPECT_EQ(error_of([&] { load_scene(generated, {"mill.lifters=10000000"}); }),
            "--set mill.lifters: must be at most 100000 (got 10000000)");
  EXPECT_EQ(error_of([&] { load_scene(generated, {"mill.lifters=-1"}); }), "--set mill.lifters: must be >= 0");
  // The limit itself is accepted (a mesh-file scene, where the count is informational).
  EXPECT_EQ(load_scene(kScenes + "lab-2d.toml", {"mill.lifters=100000"}).lifters, 100000);
}

// A generated end wall is a grid of 0.1 m cells; its cell count was unbounded:
// mill.radius = 1000 (a radius in mm) asked for 4e8 cells (a hang, then out of memory),
// and 1e10 overflowed the int (undefined behaviour). Now at most 256 cells a side.
// Corpus: scene/regress-plate-cells-radius-in-mm, regress-plate-cells-int-overflow.
TEST(FuzzRegression, GeneratedEndWallCellsAreBounded) {
  for (double radius : {1000.0, 1e10}) {
    LifterMillParams p;
    p.inner_radius = radius;
    const MillParts m = make_lifter_mill(p);
    EXPECT_EQ(m.back.triangles.size(), 2u * 256 * 256) << radius;
    EXPECT_EQ(m.front.triangles.size(), 2u * 256 * 256) << radius;
    double reach = 0;
    for (const Vec3& v : m.back.vertices) {
      ASSERT_TRUE(std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z())) << radius;
      reach = std::max(reach, std::abs(v.x()));
    }
    EXPECT_DOUBLE_EQ(reach, 1.02 * radius);  // still a little wider than the shell
  }
  // Up to a 12.5 m radius the cells stay 0.1 m: 12.5 m gives ceil(2.04 * 12.5 / 0.1) = 255.
  LifterMillParams p;
  p.inner_radius = 12.5;
  EXPECT_EQ(make_lifter_mill(p).back.triangles.size(), 2u * 255 * 255);
  // Through the scene: the radius in mm loads (a 1 km mill is not refused here) and quickly.
  const MillModel m = load_scene(kScenes + "lab-2d-generated.toml", {"mill.radius=1000"});
  bool back = false;
  for (const auto& part : m.parts) {
    if (part.name != "back") continue;
    back = true;
    EXPECT_EQ(part.mesh.triangles.size(), 2u * 256 * 256);
  }
  EXPECT_TRUE(back);
}

}  // namespace
}  // namespace millsim::test
