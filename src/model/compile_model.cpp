#include "model/compile_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"

namespace millsim {

Mat3 solid_inertia(Shape shape, double mass, double radius, double length) {
  if (shape == Shape::Sphere) return Mat3::Identity() * (0.4 * mass * radius * radius);
  const double perp = mass * (3 * radius * radius + length * length) / 12.0;
  return Vec3(perp, 0.5 * mass * radius * radius, perp).asDiagonal();
}

double contact_duration(double kn, double zeta_n, double m_eff) {
  return M_PI / (std::sqrt(kn / m_eff) * std::sqrt(1 - zeta_n * zeta_n));
}

namespace {

void principal_axes(BodyModel& b, const std::string& key) {
  if ((b.inertia - b.inertia.transpose()).norm() > 1e-12 * b.inertia.norm())
    throw InputError(key + ".inertia: must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(b.inertia);
  if (eig.eigenvalues().minCoeff() <= 0) throw InputError(key + ".inertia: must be positive definite");
  const Vec3 p = eig.eigenvalues();
  // Triangle inequality of principal moments: anything else is not a rigid body.
  if (p[0] + p[1] < p[2] * (1 - 1e-9) || p[0] + p[2] < p[1] * (1 - 1e-9) || p[1] + p[2] < p[0] * (1 - 1e-9))
    throw InputError(key + ".inertia: principal moments violate I1 + I2 >= I3");
  b.principal = p;
  b.R_bp = eig.eigenvectors();
  if (b.R_bp.determinant() < 0) b.R_bp.col(2) *= -1;
  b.rolling_inertia = p.mean() + b.mass * b.radius * b.radius;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

void compile_model(MillModel& m, const StepChoice& choice) {
  for (int i = 0; i < m.body_count(); ++i) {
    BodyModel& b = m.bodies[i];
    const std::string key = b.instrumented ? "instrumented." + b.name : "charge";
    if (!(b.mass > 0)) throw InputError(key + ".mass: must be > 0");
    if (!(b.radius > 0)) throw InputError(key + ".diameter: must be > 0");
    if (b.shape == Shape::Cylinder && !(b.length > 0)) throw InputError(key + ".length: must be > 0");
    if (b.shape == Shape::Hull && m.backend != CollisionBackend::Bullet)
      throw InputError(key + ".shape: a hull needs Bullet's narrowphase (simulation.collision = \"bullet\" or \"auto\")");
    principal_axes(b, key);
    if (m.mill_radius > 0 && (b.bounding_radius() >= 0.5 * m.mill_radius ||
                              (m.mill_length > 0 && (b.shape == Shape::Cylinder ? b.length : 2 * b.radius) >= m.mill_length)))
      throw InputError(key + ": the body (bounding diameter " + fmt(2 * b.bounding_radius()) +
                       " m) is too large for the mill (radius " + fmt(m.mill_radius) + " m, length " +
                       fmt(m.mill_length) + " m)");
  }
  const std::size_t nm = m.materials.size();
  if (m.pairs.size() != nm * nm) throw InputError("interactions: pair table incomplete");

  // The stiffest pair sets the step: every (mass, material) group against every
  // other group and against every mesh part.
  struct Group { double mass; int material; };
  std::vector<Group> groups;
  for (const auto& b : m.bodies) {
    bool seen = false;
    for (const auto& g : groups) seen |= (g.mass == b.mass && g.material == b.material);
    if (!seen) groups.push_back({b.mass, b.material});
  }
  double tc = std::numeric_limits<double>::infinity();
  std::string which;
  auto consider = [&](double m_eff, int ma, int mb) {
    const PairParams& p = m.pair(ma, mb);
    const double t = contact_duration(p.kn, p.zeta_n, m_eff);
    if (t < tc) {
      tc = t;
      which = m.materials[ma] + "-" + m.materials[mb];
    }
  };
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (std::size_t h = g; h < groups.size(); ++h) {
      if (g == h && m.body_count() < 2) continue;
      consider(groups[g].mass * groups[h].mass / (groups[g].mass + groups[h].mass), groups[g].material, groups[h].material);
    }
    for (const auto& part : m.parts) consider(groups[g].mass, groups[g].material, part.material);
  }
  if (!std::isfinite(tc)) tc = 1e-3;  // a lone body with nothing to touch
  m.contact_time = tc;
  m.dt = choice.dt > 0 ? choice.dt : choice.dt_fraction * tc;
  if (m.dt > tc / 10)
    throw InputError("simulation.dt: " + fmt(m.dt) + " s exceeds t_c/10 = " + fmt(tc / 10) +
                     " s (contact time t_c = " + fmt(tc) + " s of the stiffest pair, " + which + ")");
  if (!(m.duration >= 0)) throw InputError("simulation.duration: must be >= 0");
  // The run loop counts steps in 64-bit integers; far below that, a run of more
  // than 1e10 steps is a unit slip (duration in ms, dt in us), not a study.
  const double steps = (m.settle_time + m.duration) / m.dt;
  if (!(steps <= kMaxSteps))
    throw InputError(std::string(choice.dt > 0 ? "simulation.dt: " : "simulation.duration: ") + fmt(m.settle_time) +
                     " s settling + " + fmt(m.duration) +
                     " s driven at dt = " + fmt(m.dt) + " s is " + fmt(steps) + " steps, more than " + fmt(kMaxSteps));
  // Whole steps: the drive then starts at exactly t = 0 and outputs land on steps.
  m.settle_time = std::ceil(m.settle_time / m.dt - 1e-9) * m.dt;
}

}  // namespace millsim
