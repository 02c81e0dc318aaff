#pragma once
// Small models built in code for the physics tests: a few spheres, a flat
// floor mesh, one material pair. Each test states its own numbers.
#include <memory>
#include <vector>

#include "contact/contact_law.hpp"
#include "dynamics/initial_state.hpp"
#include "dynamics/step.hpp"
#include "model/compile_model.hpp"
#include "model/model.hpp"

namespace millsim::test {

inline BodyModel sphere(double radius, double mass, int material = 0) {
  BodyModel b;
  b.shape = Shape::Sphere;
  b.radius = radius;
  b.mass = mass;
  b.inertia = solid_inertia(Shape::Sphere, mass, radius, 0);
  b.material = material;
  return b;
}

// A solid cylinder; its axis is the body-frame y axis.
inline BodyModel cylinder(double radius, double length, double mass, int material = 0) {
  BodyModel b;
  b.shape = Shape::Cylinder;
  b.radius = radius;
  b.length = length;
  b.mass = mass;
  b.inertia = solid_inertia(Shape::Cylinder, mass, radius, length);
  b.material = material;
  return b;
}

// A square floor in the plane y = 0, normal +y, cut into n x n cells of two triangles.
inline TriangleMesh floor_mesh(double half, int n = 1) {
  TriangleMesh m;
  const double h = 2 * half / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back(Vec3(-half + i * h, 0, -half + j * h));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      // Counter-clockwise seen from +y.
      m.triangles.push_back({a, d, b});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

struct ModelSpec {
  std::vector<BodyModel> bodies;
  std::vector<TriangleMesh> parts;
  PairParams pair;
  Vec3 gravity{0, -9.81, 0};
  ContactLawNames law;
  double alpha = 1.0, omega0 = 0.01;
  double dt_fraction = 0.02;
  CollisionBackend backend = CollisionBackend::Analytic;
  bool planar = false;
};

inline MillModel make_model(const ModelSpec& spec) {
  MillModel m;
  m.bodies = spec.bodies;
  m.charge_count = static_cast<int>(spec.bodies.size());
  for (std::size_t p = 0; p < spec.parts.size(); ++p) m.parts.push_back(MeshPart{"part" + std::to_string(p), spec.parts[p], 0});
  m.materials = {"test"};
  m.pairs = {spec.pair};
  m.gravity = spec.gravity;
  m.backend = spec.backend;
  m.planar = spec.planar;
  const double alpha = spec.alpha, omega0 = spec.omega0;
  m.law = std::make_shared<ContactLaw>(spec.law, [alpha, omega0](const std::string& key, double fallback) {
    if (key == "alpha") return alpha;
    if (key == "rolling_omega0") return omega0;
    return fallback;
  });
  StepChoice c;
  c.dt_fraction = spec.dt_fraction;
  compile_model(m, c);
  return m;
}

inline PairParams pair(double kn, double zeta, double mu) {
  PairParams p;
  p.kn = p.kt = kn;
  p.zeta_n = p.zeta_t = zeta;
  p.mu = mu;
  return p;
}

}  // namespace millsim::test

#include "geometry/lifter_mill.hpp"

namespace millsim::test {

// A lab mill (R = 0.762 m, 12 lifters) of the given length with `count` balls.
inline MillModel mill_model(double length, int count, double lifter_angle_deg, const PairParams& p,
                            double omega = 0, double settle = 0, double radius = 0.0253, double mass = 0.0438) {
  LifterMillParams lp;
  lp.length = length;
  lp.lifter_angle_deg = lifter_angle_deg;
  const MillParts parts = make_lifter_mill(lp);
  ModelSpec spec;
  spec.bodies.assign(count, sphere(radius, mass));
  spec.parts = {parts.shell, parts.back, parts.front};
  spec.pair = p;
  MillModel m;
  m.bodies = spec.bodies;
  m.charge_count = count;
  for (std::size_t k = 0; k < spec.parts.size(); ++k) m.parts.push_back(MeshPart{"part" + std::to_string(k), spec.parts[k], 0});
  m.materials = {"test"};
  m.pairs = {p};
  m.mill_radius = lp.inner_radius;
  m.mill_length = length;
  m.pe_origin = Vec3(0, -lp.inner_radius, 0);
  m.drive.omega = omega;
  m.drive.ramp_time = 0;
  m.settle_time = settle;
  m.law = std::make_shared<ContactLaw>(ContactLawNames{}, [](const std::string&, double f) { return f; });
  compile_model(m, StepChoice{});
  return m;
}

}  // namespace millsim::test
