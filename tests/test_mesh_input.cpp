// Issue 14, item 7: the mesh loader refuses what it used to drop silently or
// pass on to the contact code: a non-finite vertex (named by its index and
// values), a face that is not a triangle, and a degenerate face (named by its
// index). ASCII and binary STL, written here.
#include <gtest/gtest.h>

#include <string>

#include "geometry/mesh_loader.hpp"
#include "geometry/stl_writer.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string what = "scenes/x.toml: mill.parts[0].mesh";

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// An ASCII STL with one facet per triple of corner strings.
std::string ascii_stl(const std::vector<std::array<std::string, 3>>& facets) {
  std::string s = "solid t\n";
  for (const auto& f : facets) {
    s += "facet normal 0 0 1\nouter loop\n";
    for (const std::string& v : f) s += "vertex " + v + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid t\n";
}

std::string load_error(const std::string& path, double scale = 1.0) {
  return error_of([&] { load_mesh(path, scale, what); });
}

TEST(MeshInput, AsciiStlNanVertexIsRefusedByIndexAndValue) {
  TempDir d;
  const std::string p = d / "nan.stl";
  write_text(p, ascii_stl({{"0 0 0", "1 0 0", "0 1 0"}, {"0 0 0", "1 0 0", "0 nan 0"}}));
  // Without vertex joining a vertex's index is its place in the file: 3 * facet + corner.
  EXPECT_EQ(load_error(p), what + ": " + p + ": vertex 5 (0, nan, 0) of face 1 is not finite");
}

TEST(MeshInput, AsciiStlInfiniteVertexIsRefused) {
  TempDir d;
  const std::string p = d / "inf.stl";
  write_text(p, ascii_stl({{"0 0 0", "1e999 0 0", "0 1 0"}}));
  EXPECT_EQ(load_error(p), what + ": " + p + ": vertex 1 (inf, 0, 0) of face 0 is not finite");
}

TEST(MeshInput, BinaryStlNanVertexIsRefused) {
  TempDir d;
  const std::string p = d / "nan_bin.stl";
  TriangleMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, NAN)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  write_stl(m, p, "t");
  EXPECT_EQ(load_error(p), what + ": " + p + ": vertex 5 (0, 0, nan) of face 1 is not finite");
}

TEST(MeshInput, VertexOverflowingOnceScaledIsRefused) {
  TempDir d;
  const std::string p = d / "big.stl";
  write_text(p, ascii_stl({{"0 0 0", "1e38 0 0", "0 1 0"}}));
  EXPECT_EQ(load_error(p, 1e300),
            what + ": " + p + ": vertex 1 (9.99999968e+37, 0, 0) of face 0 is not finite once transformed and scaled");
}

TEST(MeshInput, FaceWithTwoCornersAtOnePositionIsRefused) {
  TempDir d;
  const std::string p = d / "degenerate.stl";
  write_text(p, ascii_stl({{"0 0 0", "1 0 0", "0 1 0"}, {"0 0 0", "1 0 0", "1 0 0"}}));
  EXPECT_EQ(load_error(p),
            what + ": " + p + ": face 1 is degenerate (corners (0, 0, 0), (1, 0, 0), (1, 0, 0) m enclose no area)");
}

TEST(MeshInput, FaceWithCollinearCornersIsRefused) {
  TempDir d;
  const std::string p = d / "collinear.stl";
  TriangleMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  m.triangles = {{0, 1, 2}};
  write_stl(m, p, "t");
  EXPECT_EQ(load_error(p, 0.5),
            what + ": " + p + ": face 0 is degenerate (corners (0, 0, 0), (0.5, 0, 0), (1, 0, 0) m enclose no area)");
}

TEST(MeshInput, LineAmongTrianglesIsRefusedByFace) {
  TempDir d;
  const std::string p = d / "line.obj";
  write_text(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n");
  const std::string msg = load_error(p);
  const std::string head = what + ": " + p + ": ";
  EXPECT_EQ(msg.rfind(head, 0), 0u) << msg;
  EXPECT_NE(msg.find("face "), std::string::npos) << msg;
  EXPECT_NE(msg.find(" has 2 corners, not 3 (a point or a line, not a triangle)"), std::string::npos) << msg;
}

TEST(MeshInput, AGoodMeshStillLoads) {
  TempDir d;
  const std::string p = d / "good.stl";
  write_text(p, ascii_stl({{"0 0 0", "1 0 0", "0 1 0"}, {"1 0 0", "1 1 0", "0 1 0"}}));
  const TriangleMesh m = load_mesh(p, 2.0, what);
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 4u);  // corners at one position are still joined
}

}  // namespace
}  // namespace millsim::test
