// The lab mill generator, its STL export and the mesh loader: geometry
// conventions (radius, facing, lifter angles) are checked as numbers because
// the contact code trusts them blindly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "geometry/lifter_mill.hpp"
#include "geometry/mesh_loader.hpp"
#include "geometry/stl_writer.hpp"

namespace millsim {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

double deg(double rad) { return rad * 180 / kPi; }
Vec3 radial(double theta) { return {std::cos(theta), std::sin(theta), 0}; }
Vec3 tangent(double theta) { return {-std::sin(theta), std::cos(theta), 0}; }
double polar_radius(const Vec3& p) { return std::hypot(p.x(), p.y()); }
Vec3 centroid(const TriangleMesh& m, std::size_t t) {
  const auto& f = m.triangles[t];
  return (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3;
}

// Per the header's triangle-order contract: lifter k's leading face is
// triangles 2n+4k, 2n+4k+1; its trailing face the next two.
std::size_t leading(const LifterMillParams& p, int k) { return 2 * p.segments + 4 * k; }
std::size_t trailing(const LifterMillParams& p, int k) { return leading(p, k) + 2; }
double foot_theta(const LifterMillParams& p, int k) {
  return (p.first_lifter_deg + k * 360.0 / p.lifters) * kPi / 180;
}

// Corners of a lifter face split by radius: the two at the shell, the two at the apex.
struct FaceEnds {
  Vec3 shell, inner;
};
FaceEnds face_ends(const TriangleMesh& m, std::size_t t, double R) {
  FaceEnds e{Vec3::Constant(NAN), Vec3::Constant(NAN)};
  for (int c = 0; c < 3; ++c) {
    const Vec3& v = m.vertices[m.triangles[t][c]];
    if (v.z() != 0) continue;
    (std::abs(polar_radius(v) - R) < 1e-12 ? e.shell : e.inner) = v;
  }
  return e;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() / ("millsim_test_lifter_mill_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name, const std::string& content) const {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  fs::path dir;
};

TEST(LifterMill, TriangleCounts) {
  const LifterMillParams p;
  const MillParts m = make_lifter_mill(p);
  EXPECT_EQ(m.shell.triangles.size(), 2u * 360 + 4u * 12);
  // End walls: a 16 x 16 grid plate covering the 1.524 m disk.
  EXPECT_EQ(m.back.triangles.size(), 2u * 16 * 16);
  EXPECT_EQ(m.front.triangles.size(), 2u * 16 * 16);
}

TEST(LifterMill, ShellVerticesLieOnTheRadiusAndSpanTheLength) {
  LifterMillParams p;
  p.lifters = 0;
  const MillParts m = make_lifter_mill(p);
  ASSERT_EQ(m.shell.vertices.size(), 720u);
  for (const Vec3& v : m.shell.vertices) {
    EXPECT_NEAR(polar_radius(v), p.inner_radius, 1e-12);
    EXPECT_TRUE(v.z() == 0 || v.z() == p.length) << v.z();
  }
  // The plates cover the whole disk of the shell.
  for (const TriangleMesh* wall : {&m.back, &m.front}) {
    double lo = 0, hi = 0;
    for (const Vec3& v : wall->vertices) {
      lo = std::min(lo, std::min(v.x(), v.y()));
      hi = std::max(hi, std::max(v.x(), v.y()));
    }
    EXPECT_LE(lo, -p.inner_radius);
    EXPECT_GE(hi, p.inner_radius);
  }
}

TEST(LifterMill, ShellFacetAreaIsTheChordPolygonTimesLength) {
  for (int segments : {12, 360}) {
    LifterMillParams p;
    p.segments = segments;
    const MillParts m = make_lifter_mill(p);
    double area = 0;
    for (int t = 0; t < 2 * segments; ++t) area += m.shell.area(t);
    const double expected = segments * 2 * p.inner_radius * std::sin(kPi / segments) * p.length;
    EXPECT_NEAR(area / expected, 1.0, 1e-9) << segments;
  }
}

TEST(LifterMill, EveryPartFacesIntoTheMill) {
  for (double angle : {0.0, 30.0, 60.0}) {
    LifterMillParams p;
    p.lifter_angle_deg = angle;
    p.first_lifter_deg = 7.5;
    const MillParts m = make_lifter_mill(p);
    const Vec3 inside(0, 0, p.length / 2);
    EXPECT_NO_THROW(validate_inward(m.shell, inside, "shell"));
    EXPECT_NO_THROW(validate_inward(m.back, inside, "back"));
    EXPECT_NO_THROW(validate_inward(m.front, inside, "front"));

    for (int t = 0; t < 2 * p.segments; ++t) {
      const Vec3 c = centroid(m.shell, t);
      EXPECT_GT(m.shell.normal(t).dot(-radial(std::atan2(c.y(), c.x()))), 0.99) << t;
    }
    for (std::size_t t = 0; t < m.back.triangles.size(); ++t) EXPECT_EQ(m.back.normal(t), Vec3(0, 0, 1)) << t;
    for (std::size_t t = 0; t < m.front.triangles.size(); ++t) EXPECT_EQ(m.front.normal(t), Vec3(0, 0, -1)) << t;

    // Leading faces face +theta (the way the mill turns), trailing faces -theta.
    for (int k = 0; k < p.lifters; ++k) {
      const Vec3 th = tangent(foot_theta(p, k));
      for (std::size_t t : {leading(p, k), leading(p, k) + 1}) {
        EXPECT_GT(m.shell.normal(t).dot(th), 0.0) << "angle " << angle << " lifter " << k;
        EXPECT_NEAR(m.shell.normal(t).z(), 0.0, 1e-15);
      }
      for (std::size_t t : {trailing(p, k), trailing(p, k) + 1}) {
        EXPECT_LT(m.shell.normal(t).dot(th), 0.0) << "angle " << angle << " lifter " << k;
        EXPECT_GT(m.shell.normal(t).dot(inside - centroid(m.shell, t)), 0.0);
      }
    }
  }
}

// CAD-style end walls (the benchmark's user mesh): a fan of `segments` slivers from
// the axis, facing into the mill, covering the regular polygon of radius 1.02 R.
TEST(LifterMill, FanWallsAreSliversFromTheAxisFacingIn) {
  LifterMillParams p;
  p.fan_walls = true;
  p.segments = 120;
  const MillParts parts = make_lifter_mill(p);
  for (const TriangleMesh* wall : {&parts.back, &parts.front}) {
    ASSERT_EQ(wall->triangles.size(), 120u);
    double area = 0;
    for (std::size_t t = 0; t < wall->triangles.size(); ++t) {
      EXPECT_EQ(wall->vertices[wall->triangles[t][0]].head<2>().norm(), 0.0);  // every sliver starts at the axis
      area += wall->area(t);
    }
    const double rim = 1.02 * p.inner_radius;
    EXPECT_NEAR(area, 0.5 * 120 * rim * rim * std::sin(2 * kPi / 120), 1e-9);
  }
  for (std::size_t t = 0; t < parts.back.triangles.size(); ++t) {
    EXPECT_NEAR(parts.back.normal(t).z(), 1.0, 1e-12);
    EXPECT_NEAR(parts.front.normal(t).z(), -1.0, 1e-12);
    EXPECT_EQ(parts.front.vertices[parts.front.triangles[t][0]].z(), p.length);
  }
}

TEST(LifterMill, ZeroAngleLeadingFaceIsRadialWithApexAtRMinusH) {
  LifterMillParams p;
  p.first_lifter_deg = 3;
  const MillParts m = make_lifter_mill(p);
  for (int k = 0; k < p.lifters; ++k) {
    const double theta = foot_theta(p, k);
    for (std::size_t t : {leading(p, k), leading(p, k) + 1})
      EXPECT_NEAR(m.shell.normal(t).dot(radial(theta)), 0.0, 1e-9) << k;
    const FaceEnds lead = face_ends(m.shell, leading(p, k), p.inner_radius);
    EXPECT_NEAR((lead.shell - p.inner_radius * radial(theta)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(polar_radius(lead.inner), p.inner_radius - p.lifter_height, 1e-12);
    // Trailing foot: lifter_base of arc behind the leading foot.
    const FaceEnds trail = face_ends(m.shell, trailing(p, k), p.inner_radius);
    const Vec3 expected_trail = p.inner_radius * radial(theta - p.lifter_base / p.inner_radius);
    EXPECT_NEAR((trail.shell - expected_trail).norm(), 0.0, 1e-12);
    EXPECT_NEAR((trail.inner - lead.inner).norm(), 0.0, 1e-15);
  }
}

TEST(LifterMill, SteepAngleMakesTheComplementWithTheShellTangent) {
  // 75 deg at the default 4 cm height is impossible on R = 0.762 (see
  // SteepFaceThatCannotReachTheApexIsRejected); 2 cm fits.
  LifterMillParams p;
  p.lifter_angle_deg = 75;
  p.lifter_height = 0.02;
  const MillParts m = make_lifter_mill(p);
  for (int k = 0; k < p.lifters; ++k) {
    const double theta = foot_theta(p, k);
    const FaceEnds lead = face_ends(m.shell, leading(p, k), p.inner_radius);
    const Vec3 up_face = (lead.inner - lead.shell).normalized();
    EXPECT_NEAR(deg(std::acos(-up_face.dot(tangent(theta)))), 15.0, 1e-6) << k;
    // The same angle seen through the winding-derived normal.
    EXPECT_NEAR(deg(std::acos(m.shell.normal(leading(p, k)).dot(-radial(theta)))), 15.0, 1e-6) << k;
    EXPECT_NEAR(polar_radius(lead.inner), p.inner_radius - p.lifter_height, 1e-12);
  }
}

TEST(LifterMill, SteepFaceThatCannotReachTheApexIsRejected) {
  LifterMillParams p;
  p.lifter_angle_deg = 75;  // reaches only R(1 - sin 75deg) = 2.6 cm deep
  try {
    make_lifter_mill(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("never reaches"), std::string::npos) << e.what();
  }
}

TEST(LifterMill, InvalidParamsThrow) {
  auto rejects = [](auto edit) {
    LifterMillParams p;
    edit(p);
    EXPECT_THROW(make_lifter_mill(p), InputError);
  };
  rejects([](LifterMillParams& p) { p.inner_radius = 0; });
  rejects([](LifterMillParams& p) { p.inner_radius = -1; });
  rejects([](LifterMillParams& p) { p.length = 0; });
  rejects([](LifterMillParams& p) { p.length = NAN; });
  rejects([](LifterMillParams& p) { p.lifter_height = 0; });
  rejects([](LifterMillParams& p) { p.lifter_base = -0.1; });
  rejects([](LifterMillParams& p) { p.lifters = -1; });
  rejects([](LifterMillParams& p) { p.segments = 11; });
  rejects([](LifterMillParams& p) { p.lifter_height = 0.5 * p.inner_radius + 1e-9; });
  rejects([](LifterMillParams& p) { p.lifter_angle_deg = -5; });
  rejects([](LifterMillParams& p) { p.lifter_angle_deg = 90; });
  rejects([](LifterMillParams& p) {  // apex 0.08 m of arc behind the foot, base only 0.05
    p.lifter_angle_deg = 60;
    p.lifter_base = 0.05;
  });
  rejects([](LifterMillParams& p) { p.lifter_base = 0.5; });  // 12 * 0.5 m > 2 pi 0.762 m
  LifterMillParams ok;
  ok.lifters = 0;
  EXPECT_NO_THROW(make_lifter_mill(ok));
  ok.segments = 12;
  ok.lifter_height = 0.5 * ok.inner_radius;
  EXPECT_NO_THROW(make_lifter_mill(ok));
}

using MeshFiles = TempDir;

TEST_F(MeshFiles, StlRoundTripKeepsCountPositionsAndWinding) {
  LifterMillParams p;
  p.segments = 48;
  p.lifter_angle_deg = 30;
  const MillParts m = make_lifter_mill(p);
  for (const TriangleMesh* part : {&m.shell, &m.back, &m.front}) {
    const std::string path = (dir / "part.stl").string();
    write_stl(*part, path, "part");
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    EXPECT_EQ(fs::file_size(path), 84 + 50 * part->triangles.size());
    const TriangleMesh read = load_mesh(path, 1.0, "test");
    ASSERT_EQ(read.triangles.size(), part->triangles.size());
    for (std::size_t t = 0; t < part->triangles.size(); ++t) {
      // Float precision: within half a float ulp of the double we wrote. (A
      // double(float(x)) reference is not usable: GCC 12.2's SLP vectorizer
      // at -O2 drops such round trips.)
      for (int c = 0; c < 3; ++c) {
        const Vec3& original = part->vertices[part->triangles[t][c]];
        const Vec3& loaded = read.vertices[read.triangles[t][c]];
        for (int k = 0; k < 3; ++k)
          EXPECT_LE(std::abs(loaded[k] - original[k]), std::ldexp(std::abs(original[k]), -24))
              << "triangle " << t << " corner " << c;
      }
      EXPECT_GT(read.normal(t).dot(part->normal(t)), 1 - 1e-6) << t;  // same winding
    }
  }
  // Corners at the same position are joined again (assimp alone keeps the
  // three corners of every STL facet apart): the wall's grid points.
  const std::string path = (dir / "front.stl").string();
  write_stl(m.front, path, "front");
  EXPECT_EQ(load_mesh(path, 1.0, "test").vertices.size(), m.front.vertices.size());
}

TEST_F(MeshFiles, LoadMeshAppliesScale) {
  LifterMillParams p;
  p.segments = 12;
  const MillParts m = make_lifter_mill(p);
  const std::string path = (dir / "back.stl").string();
  write_stl(m.back, path, "back");
  const TriangleMesh mm = load_mesh(path, 1000.0, "test");
  const TriangleMesh one = load_mesh(path, 1.0, "test");
  for (std::size_t i = 0; i < one.vertices.size(); ++i) EXPECT_EQ(mm.vertices[i], 1000.0 * one.vertices[i]);
  EXPECT_THROW(load_mesh(path, 0.0, "test"), InputError);
}

TEST_F(MeshFiles, LoadMeshErrorsNameTheSourceAndTheFile) {
  auto message = [](const std::string& path) -> std::string {
    try {
      load_mesh(path, 1.0, "scenes/x.toml: mill.parts[0].mesh");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string missing = (dir / "missing.stl").string();
  const std::string empty = file("empty.stl", "");
  const std::string garbage = file("garbage.stl", "this is not a mesh at all\n\x01\x02\x03");
  const std::string no_facets = file("no_facets.stl", std::string(80, ' ') + std::string(4, '\0'));
  const std::string lines_only = file("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  for (const std::string& path : {missing, empty, garbage, no_facets, lines_only}) {
    const std::string msg = message(path);
    EXPECT_EQ(msg.rfind("scenes/x.toml: mill.parts[0].mesh: " + path + ": ", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  EXPECT_NE(message(missing).find("not found"), std::string::npos);
  EXPECT_NE(message(lines_only).find("no triangles"), std::string::npos) << message(lines_only);
}

TEST(ValidateInward, RejectsFlippedAndDegenerateMeshes) {
  LifterMillParams p;
  const MillParts m = make_lifter_mill(p);
  const Vec3 inside(0, 0, p.length / 2);
  TriangleMesh flipped = m.shell;
  for (auto& f : flipped.triangles) std::swap(f[1], f[2]);
  try {
    validate_inward(flipped, inside, "shell.stl");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(" of 768 triangles"), std::string::npos) << msg;
    EXPECT_NE(msg.find("normals point into the mill"), std::string::npos) << msg;
  }
  TriangleMesh flipped_back = m.back;
  for (auto& f : flipped_back.triangles) std::swap(f[1], f[2]);
  EXPECT_THROW(validate_inward(flipped_back, inside, "back"), InputError);

  TriangleMesh degenerate;
  degenerate.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  degenerate.triangles = {{0, 1, 2}};
  EXPECT_THROW(validate_inward(degenerate, inside, "flat"), InputError);
  EXPECT_THROW(validate_inward(TriangleMesh{}, inside, "empty"), InputError);
}

TEST_F(MeshFiles, WriteStlFailureNamesThePath) {
  const std::string path = (dir / "no" / "such" / "dir" / "x.stl").string();
  try {
    write_stl(make_lifter_mill({}).back, path, "x");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(MeshFiles, MillMeshCommandWritesThreeParts) {
  const std::string out = (dir / "mill").string();
  const std::string cmd = std::string(MILLSIM_BINARY) + " mill-mesh --segments 24 --lifters 4 --out " + out + " > " +
                          (dir / "log").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(load_mesh(out + "/shell.stl", 1, "t").triangles.size(), 2u * 24 + 4u * 4);
  EXPECT_EQ(load_mesh(out + "/back.stl", 1, "t").triangles.size(), 2u * 16 * 16);
  EXPECT_EQ(load_mesh(out + "/front.stl", 1, "t").triangles.size(), 2u * 16 * 16);
  const std::string bad = std::string(MILLSIM_BINARY) + " mill-mesh --angle 75 --out " + out + " 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace millsim
