#include "geometry/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace millsim {
namespace {

// InputError messages are one line; assimp's are not always.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// Shortest text that reads back as the same value ("nan", "inf", "-1.5").
std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(9) << x;
  return s.str();
}
std::string num(const Vec3& p) { return num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()); }

struct Merger {
  TriangleMesh mesh;
  // STL stores every corner separately with its facet normal, so assimp's
  // JoinIdenticalVertices (which also compares normals) leaves sharp edges
  // unjoined; joining by exact position gives one connected surface.
  std::map<std::array<double, 3>, int> index_of;

  int vertex(const Vec3& p) {
    const auto [it, inserted] = index_of.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(p);
    return it->second;
  }

  void add(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale,
           const std::string& where) {
    const aiMatrix4x4 to_file = parent * node.mTransformation;
    // A mirroring node transform would turn every face of its meshes inside
    // out; undo that so faces keep the facing the file shows.
    const bool mirrored = to_file.Determinant() < 0;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      const unsigned mesh_index = node.mMeshes[m];
      const aiMesh& am = *scene.mMeshes[mesh_index];
      // Named "mesh M face F" only when the file holds more than one mesh.
      const std::string in = where + ": " + (scene.mNumMeshes > 1 ? "mesh " + std::to_string(mesh_index) + " " : "");
      for (unsigned f = 0; f < am.mNumFaces; ++f) {
        const aiFace& face = am.mFaces[f];
        // Points and lines survive triangulation; a shell with them has a hole.
        if (face.mNumIndices != 3)
          throw InputError(in + "face " + std::to_string(f) + " has " + std::to_string(face.mNumIndices) +
                           " corners, not 3 (a point or a line, not a triangle)");
        std::array<int, 3> tri;
        for (int c = 0; c < 3; ++c) {
          const unsigned vi = face.mIndices[c];
          const aiVector3D v = to_file * am.mVertices[vi];
          const Vec3 p = scale * Vec3(v.x, v.y, v.z);
          if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) {
            const aiVector3D& raw = am.mVertices[vi];
            const bool raw_finite = std::isfinite(raw.x) && std::isfinite(raw.y) && std::isfinite(raw.z);
            throw InputError(in + "vertex " + std::to_string(vi) + " (" + num(raw.x) + ", " + num(raw.y) + ", " +
                             num(raw.z) + ") of face " + std::to_string(f) +
                             (raw_finite ? " is not finite once transformed and scaled" : " is not finite"));
          }
          tri[c] = vertex(p);
        }
        const Vec3& a = mesh.vertices[tri[0]];
        const Vec3& b = mesh.vertices[tri[1]];
        const Vec3& c = mesh.vertices[tri[2]];
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || !((b - a).cross(c - a).squaredNorm() > 0))
          throw InputError(in + "face " + std::to_string(f) + " is degenerate (corners (" + num(a) + "), (" + num(b) +
                           "), (" + num(c) + ") m enclose no area)");
        if (mirrored) std::swap(tri[1], tri[2]);
        mesh.triangles.push_back(tri);
      }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) add(scene, *node.mChildren[c], to_file, scale, where);
  }
};

}  // namespace

TriangleMesh load_mesh(const std::string& path, double scale, const std::string& what) {
  const std::string where = what + ": " + path;
  if (!std::isfinite(scale) || scale <= 0)
    throw InputError(what + ": scale must be a positive number (got " + std::to_string(scale) + ")");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(where + ": file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(where + ": not a regular file");

  Assimp::Importer importer;
  // No other post-processing: steps such as aiProcess_FindDegenerates or
  // aiProcess_FindInvalidData would remove the faces and values refused below
  // before they are seen. Without aiProcess_JoinIdenticalVertices a vertex's
  // index is its place in the file (for STL, 3 * facet + corner); Merger joins
  // by position anyway.
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || !scene->mRootNode)
    throw InputError(where + ": cannot read mesh: " + one_line(importer.GetErrorString()));

  // A file of only points and lines has no surface at all: say that, rather
  // than name its first face.
  bool any_triangle = false;
  for (unsigned m = 0; m < scene->mNumMeshes && !any_triangle; ++m)
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces && !any_triangle; ++f)
      any_triangle = scene->mMeshes[m]->mFaces[f].mNumIndices == 3;
  if (!any_triangle) throw InputError(where + ": the file contains no triangles");
  Merger merger;
  merger.add(*scene, *scene->mRootNode, aiMatrix4x4(), scale, where);
  if (merger.mesh.triangles.empty()) throw InputError(where + ": the file contains no triangles");
  return std::move(merger.mesh);
}

void validate_inward(const TriangleMesh& mesh, const Vec3& interior_point, const std::string& what) {
  double total = 0, away = 0;
  std::size_t away_count = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const Vec3& a = mesh.vertices[f[0]];
    const Vec3& b = mesh.vertices[f[1]];
    const Vec3& c = mesh.vertices[f[2]];
    const Vec3 n2 = (b - a).cross(c - a);  // twice the area, along the normal
    const Vec3 centroid = (a + b + c) / 3;
    const double area = 0.5 * n2.norm();
    total += area;
    if (n2.dot(interior_point - centroid) < 0) {
      away += area;
      ++away_count;
    }
  }
  if (!(total > 0)) throw InputError(what + ": the mesh is degenerate (zero total area)");
  if (away > 0.5 * total) {
    std::ostringstream s;
    s << what << ": " << away_count << " of " << mesh.triangles.size() << " triangles (" << 100 * away / total
      << "% of the area) face away from the mill interior; the winding must make normals point into the mill";
    throw InputError(s.str());
  }
}

}  // namespace millsim
