#include "geometry/mesh_inertia.hpp"

#include "core/error.hpp"

namespace millsim {

MeshMass mesh_mass(const TriangleMesh& mesh, const std::string& what) {
  // Per tetrahedron (0, a, b, c): volume det/6, centroid (a+b+c)/4, and the
  // covariance  det/120 (sum_i v_i v_i^T + (sum_i v_i)(sum_i v_i)^T), which is the
  // canonical tetrahedron's second moment carried by the linear map [a b c].
  double vol = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();  // integral of x x^T over the solid
  for (const auto& f : mesh.triangles) {
    const Vec3& a = mesh.vertices[f[0]];
    const Vec3& b = mesh.vertices[f[1]];
    const Vec3& c = mesh.vertices[f[2]];
    const double det = a.dot(b.cross(c));
    vol += det / 6.0;
    first += det / 24.0 * (a + b + c);
    const Vec3 s = a + b + c;
    second += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(vol > 0))
    throw InputError(what + ": the mesh encloses no volume (" + std::to_string(vol) +
                     " m^3); a body's mesh must be closed with its faces wound outward");
  MeshMass out;
  out.volume = vol;
  out.centroid = first / vol;
  const Mat3 c = second - vol * out.centroid * out.centroid.transpose();  // about the centroid
  out.inertia = Mat3::Identity() * c.trace() - c;
  return out;
}

}  // namespace millsim
