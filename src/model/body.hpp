#pragma once
// Immutable description of one rigid body of the charge (or an instrumented body).
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace millsim {

// Hull: the convex hull of a mesh file's vertices (worn balls, ore fragments).
enum class Shape { Sphere, Cylinder, Hull };

struct BodyModel {
  std::string name;           // "" for anonymous charge bodies
  Shape shape = Shape::Sphere;
  double radius = 0;          // m
  double length = 0;          // m, cylinders only; the axis is the body-frame y axis
  // Hull only: the vertices, body frame, about the centroid (m); radius is then the
  // largest vertex distance from the centroid (the bounding sphere).
  std::shared_ptr<const std::vector<Vec3>> hull;
  std::string hull_mesh;      // where the vertices came from, for messages and run files
  double volume() const {
    if (shape == Shape::Sphere) return 4.0 / 3.0 * M_PI * radius * radius * radius;
    if (shape == Shape::Cylinder) return M_PI * radius * radius * length;
    return hull_volume;
  }
  double hull_volume = 0;     // m^3, Hull only
  double mass = 0;            // kg
  Mat3 inertia = Mat3::Zero();  // kg m^2, body frame, as given (off-diagonal terms allowed)
  // The integrator works in principal axes: inertia = R_bp * diag(principal) * R_bp^T,
  // R_bp taking principal-frame vectors to body-frame vectors.
  Vec3 principal = Vec3::Zero();
  Mat3 R_bp = Mat3::Identity();
  double rolling_inertia = 0;  // kg m^2, mean principal moment + m R^2 (rolling resistance)
  int material = 0;
  bool instrumented = false;
  std::optional<Vec3> start;  // m, given start position; otherwise placed

  // Equal principal moments (a sphere): no gyroscopic term, and a turn about w is exact.
  bool isotropic() const { return principal.maxCoeff() - principal.minCoeff() <= 1e-12 * principal.maxCoeff(); }
  // The same shape in the same principal frame, so that one collision shape serves both.
  bool same_geometry(const BodyModel& o) const {
    return shape == o.shape && radius == o.radius && length == o.length && hull == o.hull && R_bp == o.R_bp;
  }

  double bounding_radius() const {
    return shape == Shape::Cylinder ? std::sqrt(radius * radius + 0.25 * length * length) : radius;
  }
};

}  // namespace millsim
