// Charge bodies of any convex shape (shape = "hull"): mass properties from the mesh,
// contacts through Bullet's narrowphase, then the project's merge and law.
//  - mesh_mass: a box's volume, centroid and inertia in closed form (m (b^2 + c^2) / 12
//    ...), an icosphere's against the sphere it approximates, a mesh wound inward refused;
//  - a cube on a plane tilted below the friction angle stays; above it slides at
//    a = g (sin(theta) - mu cos(theta));
//  - an icosphere hull rebounds with the analytic sphere's restitution
//    exp(-pi zeta / sqrt(1 - zeta^2)) and, launched sliding, starts rolling at
//    v0 / (1 + I / (m r^2)) (5/7 v0 for a solid sphere), both within 2 %;
//  - a scene's charge.shape = "hull" reads its mesh, picks Bullet under collision =
//    "auto", and is refused with collision = "analytic".
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>

#include "core/error.hpp"
#include "dynamics/energy.hpp"
#include "fixtures.hpp"
#include "geometry/mesh_inertia.hpp"
#include "geometry/stl_writer.hpp"
#include "scene/load_scene.hpp"

namespace millsim::test {
namespace {

// An axis-aligned box of the given sides about the origin, faces wound outward.
TriangleMesh box(double a, double b, double c) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back(Vec3((k & 1 ? 0.5 : -0.5) * a, (k & 2 ? 0.5 : -0.5) * b, (k & 4 ? 0.5 : -0.5) * c));
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// An icosahedron subdivided `levels` times, vertices on the sphere of radius r, outward.
TriangleMesh icosphere(double r, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  for (const Vec3& v : {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t), Vec3(0, 1, t),
                        Vec3(0, -1, -t), Vec3(0, 1, -t), Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)})
    m.vertices.push_back(v.normalized() * r);
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized() * r);
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : m.triangles) {
      const int a = middle(f[0], f[1]), b = middle(f[1], f[2]), c = middle(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = next;
  }
  return m;
}

BodyModel hull_body(const TriangleMesh& mesh, double mass) {
  const MeshMass mm = mesh_mass(mesh, "test mesh");
  BodyModel b;
  b.shape = Shape::Hull;
  b.mass = mass;
  auto points = std::make_shared<std::vector<Vec3>>();
  for (const Vec3& v : mesh.vertices) {
    points->push_back(v - mm.centroid);
    b.radius = std::max(b.radius, points->back().norm());
  }
  b.hull = points;
  b.hull_volume = mm.volume;
  b.inertia = mm.inertia * (mass / mm.volume);
  return b;
}

TEST(MeshMass, ABoxHasItsClosedFormVolumeCentroidAndInertia) {
  TriangleMesh m = box(0.1, 0.2, 0.3);
  for (Vec3& v : m.vertices) v += Vec3(1, 2, 3);  // off the origin: the centroid must be found
  const MeshMass mm = mesh_mass(m, "box");
  const double V = 0.1 * 0.2 * 0.3;
  EXPECT_NEAR(mm.volume, V, 1e-15);
  EXPECT_NEAR((mm.centroid - Vec3(1, 2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR(mm.inertia(0, 0), V * (0.04 + 0.09) / 12, 1e-15);
  EXPECT_NEAR(mm.inertia(1, 1), V * (0.01 + 0.09) / 12, 1e-15);
  EXPECT_NEAR(mm.inertia(2, 2), V * (0.01 + 0.04) / 12, 1e-15);
  EXPECT_NEAR(mm.inertia(0, 1), 0, 1e-14);
  EXPECT_NEAR(mm.inertia(1, 2), 0, 1e-14);
}

TEST(MeshMass, AnIcosphereApproachesItsSphere) {
  const double r = 0.05;
  const MeshMass mm = mesh_mass(icosphere(r, 3), "icosphere");
  const double V = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(mm.volume / V, 1.0, 0.01);        // the inscribed polyhedron is 0.6 % short at level 3
  EXPECT_LT(mm.volume, V);
  EXPECT_NEAR(mm.inertia(0, 0) / (0.4 * mm.volume * r * r), 1.0, 0.01);
  EXPECT_NEAR(mm.inertia(0, 0), mm.inertia(2, 2), 1e-3 * mm.inertia(0, 0));
}

TEST(MeshMass, AMeshWoundInwardIsRefused) {
  TriangleMesh m = box(0.1, 0.1, 0.1);
  for (auto& f : m.triangles) std::swap(f[1], f[2]);
  try {
    mesh_mass(m, "frag.stl");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frag.stl: the mesh encloses no volume"), std::string::npos) << e.what();
  }
}

// A 5 cm steel cube on the floor with gravity tilted by theta about z.
double cube_slide(double deg, double mu, double T) {
  const double side = 0.05, mass = 7800 * side * side * side, g = 9.81, th = deg * M_PI / 180;
  ModelSpec spec;
  spec.bodies = {hull_body(box(side, side, side), mass)};
  spec.parts = {floor_mesh(2.0, 40)};
  spec.pair = pair(1e6, 0.3, mu);
  spec.gravity = Vec3(g * std::sin(th), -g * std::cos(th), 0);
  spec.backend = CollisionBackend::Bullet;
  const MillModel m = make_model(spec);
  MillState s = state_at(m, {Vec3(-1.0, 0.5 * side - mass * g * std::cos(th) / 1e6, 0.33)});
  s.time = 0;
  Workspace ws(m);
  const double x0 = s.x[0].x();
  while (s.time < T) step(m, s, ws);
  EXPECT_LT(std::abs(s.x[0].y() - 0.5 * side), 1e-3) << deg << " deg: the cube stays on its face";
  return s.x[0].x() - x0;
}

TEST(HullBodies, ACubeStaysBelowTheFrictionAngleAndSlidesAtTheAnalyticRateAbove) {
  const double mu = 0.4, g = 9.81, T = 0.5;  // friction angle 21.8 deg
  // Held: it creeps a millimetre in 0.5 s (one merged contact per face has no torsional
  // friction, so the rocking settles slowly: docs/bullet.md), where it would slide
  // 0.32 m without friction and slides 0.19 m at 30 deg.
  EXPECT_LT(std::abs(cube_slide(15.0, mu, T)), 2e-3) << "15 deg: held by friction";
  for (double deg : {30.0, 40.0}) {
    const double th = deg * M_PI / 180;
    const double a = 2 * cube_slide(deg, mu, T) / (T * T);
    const double expected = g * (std::sin(th) - mu * std::cos(th));
    EXPECT_NEAR(a, expected, 0.02 * expected) << deg << " deg";
  }
}

struct Bounce {
  double restitution, v_end, v_expected;
};

// Dropped on the floor at v0, then (a second model) launched sliding at v0 with no spin.
Bounce drop_and_slide(const BodyModel& body, CollisionBackend backend) {
  const double zeta = 0.3, v0 = 0.5, mu = 0.3;
  ModelSpec spec;
  spec.bodies = {body};
  spec.parts = {floor_mesh(2.0, 20)};
  spec.pair = pair(1e5, zeta, mu);
  spec.gravity = Vec3::Zero();
  spec.backend = backend;
  // t_c / 200: at t_c / 50 the step that ends the contact (its dashpot still pulling)
  // moves the restitution by 4 %, for a sphere as for a hull.
  spec.dt_fraction = 0.005;
  Bounce out{};
  {
    const MillModel m = make_model(spec);
    MillState s = state_at(m, {Vec3(0.13, body.radius + 1e-4, 0.27)});
    s.v[0] = Vec3(0, -v0, 0);
    Workspace ws(m);
    bool touched = false;
    for (int k = 0; k < 400000; ++k) {
      step(m, s, ws);
      touched |= !s.contacts.empty();
      if (touched && s.contacts.empty()) break;
    }
    out.restitution = s.v[0].y() / v0;
  }
  spec.gravity = Vec3(0, -9.81, 0);
  const MillModel m = make_model(spec);
  MillState s = state_at(m, {Vec3(-1.2, body.radius - body.mass * 9.81 / 1e5, 0.27)});
  s.v[0] = Vec3(v0, 0, 0);
  Workspace ws(m);
  // Sliding ends when the contact point's slip, v_x + w_z r, first falls to 0.1 % of v0.
  out.v_end = -1;
  while (s.time < 0.5) {
    step(m, s, ws);
    if (std::abs(s.v[0].x() + s.w[0].z() * body.radius) < 1e-3 * v0) {
      out.v_end = s.v[0].x();
      break;
    }
  }
  const double I = m.bodies[0].principal.mean();
  out.v_expected = v0 / (1 + I / (body.mass * body.radius * body.radius));
  return out;
}

TEST(HullBodies, AnIcosphereHullRebondsAndRollsLikeTheSphere) {
  const double r = 0.025, mass = 0.0438;
  const Bounce sph = drop_and_slide(sphere(r, mass), CollisionBackend::Analytic);
  const Bounce ico = drop_and_slide(hull_body(icosphere(r, 3), mass), CollisionBackend::Bullet);
  const double e = std::exp(-M_PI * 0.3 / std::sqrt(1 - 0.09));
  EXPECT_NEAR(sph.restitution, e, 0.02 * e);
  EXPECT_NEAR(ico.restitution, e, 0.02 * e);
  EXPECT_NEAR(ico.restitution, sph.restitution, 0.02 * sph.restitution);
  EXPECT_NEAR(sph.v_end, 5.0 / 7.0 * 0.5, 0.01 * 0.5);
  EXPECT_NEAR(ico.v_end, ico.v_expected, 0.02 * ico.v_expected);
  EXPECT_NEAR(ico.v_end, sph.v_end, 0.02 * sph.v_end);
}

// lab-3d-slice with its charge made of 20 bricks (4 x 3 x 2 cm) from an STL file.
class HullScene : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("millsim-hull-" + std::to_string(::getpid()));
  void SetUp() override {
    std::filesystem::create_directories(dir);
    write_stl(box(0.04, 0.03, 0.02), (dir / "brick.stl").string(), "brick");
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  static void replace(std::string& text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  MillModel scene(const std::string& collision, const std::string& extra = "") {
    const std::string scenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes";
    std::ifstream in(scenes + "/lab-3d-slice.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    replace(text, "collision = \"auto\"", "collision = \"" + collision + "\"");
    replace(text,
            "shape = \"sphere\"\ndiameter = 0.0506               # m\nmass = 0.0438                   # kg\n"
            "inertia = [[1.1e-5, 0.0, 0.0], [0.0, 1.1e-5, 0.0], [0.0, 0.0, 1.1e-5]]\n",
            "shape = \"hull\"\nmesh = \"" + (dir / "brick.stl").string() + "\"\nmass = 0.2\n" + extra);
    replace(text, "fill_fraction = 0.30\npacking = 0.6", "count = 20");
    return load_scene_text(text, (dir / "hull.toml").string(), scenes, {});
  }
};

TEST_F(HullScene, AHullChargeReadsItsMeshAndGoesToBullet) {
  const MillModel m = scene("auto");
  ASSERT_EQ(m.charge_count, 20);
  EXPECT_EQ(m.backend, CollisionBackend::Bullet);
  const BodyModel& b = m.bodies[0];
  EXPECT_EQ(b.shape, Shape::Hull);
  EXPECT_NEAR(b.volume(), 0.04 * 0.03 * 0.02, 1e-7 * 0.04 * 0.03 * 0.02);  // STL keeps floats
  EXPECT_NEAR(b.radius, 0.5 * std::sqrt(0.04 * 0.04 + 0.03 * 0.03 + 0.02 * 0.02), 1e-8);
  // Principal moments of the brick, ascending: m (b^2 + c^2) / 12 ...
  EXPECT_NEAR(b.principal.x(), 0.2 * (0.03 * 0.03 + 0.02 * 0.02) / 12, 1e-9);
  EXPECT_NEAR(b.principal.z(), 0.2 * (0.04 * 0.04 + 0.03 * 0.03) / 12, 1e-9);
}

TEST_F(HullScene, AHullIsRefusedWithTheAnalyticBackendOrADiameter) {
  try {
    scene("analytic");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("charge.shape: a hull needs Bullet"), std::string::npos) << e.what();
  }
  try {
    scene("auto", "diameter = 0.05\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("charge.diameter"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace millsim::test
