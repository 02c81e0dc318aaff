// The shipped scenes hold the thesis's numbers (data/thesis/thesis-data.json; ThesisData.* checks them against it),
// and mesh files in other units and axes load into the mill frame.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "geometry/lifter_mill.hpp"
#include "geometry/stl_writer.hpp"
#include "scene/load_scene.hpp"

namespace millsim::test {
namespace {

const std::string kScenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes/";

TEST(Scenes, Lab2dIsTheThesis2dConfiguration) {
  const MillModel m = load_scene(kScenes + "lab-2d.toml");
  EXPECT_EQ(m.charge_count, 37);                 // Table 4-3
  EXPECT_EQ(m.body_count(), 39);                 // + 2 instrumented disks
  EXPECT_DOUBLE_EQ(m.mill_radius, 0.762);
  EXPECT_DOUBLE_EQ(m.mill_length, 0.1016);
  EXPECT_NEAR(m.drive.omega, 0.38 * std::sqrt(9.81 / 0.762), 1e-12);  // 38 % of N_c
  const BodyModel& c = m.bodies[0];
  EXPECT_EQ(c.shape, Shape::Cylinder);
  EXPECT_DOUBLE_EQ(2 * c.radius, 0.115);         // Table 3-7
  EXPECT_DOUBLE_EQ(c.length, 0.092);
  EXPECT_DOUBLE_EQ(c.mass, 0.4843);
  EXPECT_DOUBLE_EQ(c.inertia(1, 1), 0.000937);
  const BodyModel& d = m.bodies[37];             // Table 3-1
  EXPECT_DOUBLE_EQ(d.mass, 0.66223);
  EXPECT_DOUBLE_EQ(d.inertia(0, 1), -0.000002);
  EXPECT_DOUBLE_EQ(d.inertia(1, 2), 0.000001);
  const PairParams& p = m.pair(c.material, c.material);  // Table 4-5
  EXPECT_DOUBLE_EQ(p.kn, 1e4);
  EXPECT_DOUBLE_EQ(p.kt, 1e4);
  EXPECT_DOUBLE_EQ(p.zeta_n, 0.4);
  EXPECT_DOUBLE_EQ(p.zeta_t, 0.4);
  EXPECT_DOUBLE_EQ(p.mu, 0.35);
  ASSERT_EQ(m.instruments.size(), 2u);
  EXPECT_DOUBLE_EQ(m.instruments[0].gyro->noise_sd, 0.0989);  // Table 4-1
  EXPECT_DOUBLE_EQ(m.instruments[0].gyro->range, 5.23);
  EXPECT_NEAR(m.dt, m.contact_time / 50, 1e-15);
}

TEST(Scenes, Lab3dIsTheThesis3dConfiguration) {
  const MillModel m = load_scene(kScenes + "lab-3d.toml");
  EXPECT_DOUBLE_EQ(m.mill_length, 0.3048);
  // 30 % fill at bulk packing 0.6 of 50.6 mm balls.
  const double v = 4.0 / 3.0 * M_PI * std::pow(0.0253, 3);
  EXPECT_EQ(m.charge_count, std::lround(0.3 * M_PI * 0.762 * 0.762 * 0.3048 * 0.6 / v));
  EXPECT_EQ(m.charge_count, 1475);
  EXPECT_NEAR(m.drive.omega, 0.60 * std::sqrt(9.81 / 0.762), 1e-12);
  EXPECT_DOUBLE_EQ(m.bodies[0].mass, 0.0438);     // Table 3-6
  EXPECT_DOUBLE_EQ(m.bodies[0].inertia(0, 0), 1.1e-5);
  const BodyModel& a = m.bodies.back();           // Table 3-2
  EXPECT_EQ(a.name, "aluminium_ball");
  EXPECT_DOUBLE_EQ(a.mass, 1.1708);
  EXPECT_DOUBLE_EQ(2 * a.radius, 0.1);
  EXPECT_DOUBLE_EQ(a.inertia(2, 2), 0.001387);
  EXPECT_DOUBLE_EQ(a.inertia(1, 2), -0.000001);
  // Principal axes reproduce the tensor.
  const Mat3 back = a.R_bp * a.principal.asDiagonal() * a.R_bp.transpose();
  EXPECT_LT((back - a.inertia).norm(), 1e-15);
  EXPECT_EQ(m.backend, CollisionBackend::Analytic);
}

TEST(Scenes, MeshInMillimetresAlongXLoadsIntoTheMillFrame) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("millsim_units_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  LifterMillParams p;
  p.length = 0.3048;
  MillParts parts = make_lifter_mill(p);
  // The same mill in millimetres with its axis along x and its back wall at x = 100 mm.
  auto to_file = [&](TriangleMesh mesh, const std::string& name) {
    for (auto& v : mesh.vertices) v = Vec3(1000 * v.z() + 100, 1000 * v.x(), 1000 * v.y());
    write_stl(mesh, (dir / name).string(), name);
  };
  to_file(parts.shell, "shell.stl");
  to_file(parts.back, "back.stl");
  to_file(parts.front, "front.stl");
  std::string scene;
  {
    std::ifstream in(kScenes + "lab-3d.toml");
    std::stringstream b;
    b << in.rdbuf();
    scene = b.str();
  }
  const MillModel m = load_scene_text(
      scene, "units.toml", kScenes,
      {"mill.scale=0.001", "mill.axis=\"x\"", "mill.offset=[100.0, 0.0, 0.0]",
       "mill.parts.0.mesh=\"" + (dir / "shell.stl").string() + "\"",
       "mill.parts.1.mesh=\"" + (dir / "back.stl").string() + "\"",
       "mill.parts.2.mesh=\"" + (dir / "front.stl").string() + "\""});
  // The loader joins equal corners, so compare triangle by triangle.
  ASSERT_EQ(m.parts[0].mesh.triangles.size(), parts.shell.triangles.size());
  double max_err = 0;
  for (std::size_t t = 0; t < parts.shell.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      max_err = std::max(max_err, (m.parts[0].mesh.vertices[m.parts[0].mesh.triangles[t][c]] -
                                   parts.shell.vertices[parts.shell.triangles[t][c]]).norm());
  EXPECT_LT(max_err, 1e-6) << "m (float32 STL)";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace millsim::test
