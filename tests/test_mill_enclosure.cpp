// Before a run, the mill's meshes must close around the axis (src/scene/mill_parts.cpp):
// a shell with a hole a body could leave by is refused with the angle and z of the gap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "geometry/mesh_loader.hpp"
#include "geometry/stl_writer.hpp"
#include "scene/load_scene.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

TEST(MillEnclosure, AShellWithAHoleIsRefusedNamingWhere) {
  TempDir d;
  const std::string src = std::string(MILLSIM_SOURCE_DIR);
  const TriangleMesh shell = load_mesh(src + "/assets/lab-mill-2d/shell.stl", 1.0, "shell");
  // Cut out the facets whose centres lie between 40 and 43 deg: a 4 cm slot.
  TriangleMesh holed;
  holed.vertices = shell.vertices;
  int removed = 0;
  for (const auto& t : shell.triangles) {
    const Vec3 c = (shell.vertices[t[0]] + shell.vertices[t[1]] + shell.vertices[t[2]]) / 3.0;
    const double deg = std::atan2(c.y(), c.x()) * 180 / M_PI;
    if (deg > 40 && deg < 43) {
      ++removed;
      continue;
    }
    holed.triangles.push_back(t);
  }
  ASSERT_GT(removed, 0);
  write_stl(holed, d / "shell.stl", "holed");
  std::string scene = read_text(src + "/scenes/lab-2d.toml");
  const std::string from = "../assets/lab-mill-2d/shell.stl";
  scene.replace(scene.find(from), from.size(), d / "shell.stl");
  for (const std::string part : {"back", "front"}) {
    const std::string rel = "../assets/lab-mill-2d/" + part + ".stl";
    scene.replace(scene.find(rel), rel.size(), src + "/assets/lab-mill-2d/" + part + ".stl");
  }
  std::ofstream(d / "holed.toml") << scene;
  const std::string e = error_of([&] { (void)load_scene(d / "holed.toml"); });
  EXPECT_NE(e.find("mill.parts: the mill's meshes leave a gap: a ray from the axis at 4"), std::string::npos) << e;
  std::printf("[enclosure] %s\n", e.c_str());
  // The intact shell passes, as every shipped scene does.
  EXPECT_NO_THROW((void)load_scene(src + "/scenes/lab-2d.toml"));
  EXPECT_NO_THROW((void)load_scene(src + "/scenes/lab-3d.toml"));
  EXPECT_NO_THROW((void)load_scene(src + "/scenes/lab-2d-planar.toml"));
}

TEST(MillEnclosure, AnInstrumentedBodyPlacedOutsideTheMillIsRefused) {
  const std::string scene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
  const std::string e = error_of([&] { (void)load_scene(scene, {"instrumented.0.position=[0.75, 0.0, 0.05]"}); });
  EXPECT_NE(e.find("instrumented.0.position: body outside the mill: 0.75 m from the axis plus its radius 0.0575 m > mill.radius 0.762 m"),
            std::string::npos) << e;
  const std::string z = error_of([&] { (void)load_scene(scene, {"instrumented.0.position=[0.0, -0.5, 0.02]"}); });
  EXPECT_NE(z.find("instrumented.0.position: body outside the mill: it spans z = -0.026..0.066 m"), std::string::npos) << z;
  EXPECT_NO_THROW((void)load_scene(scene, {"instrumented.0.position=[0.0, -0.5, 0.0508]"}));
}

}  // namespace
}  // namespace millsim::test
