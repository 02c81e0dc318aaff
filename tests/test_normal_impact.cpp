// Claim 1: a normal impact under the linear spring-dashpot has restitution
// exp(-pi zeta / sqrt(1 - zeta^2)) and lasts pi / (omega_0 sqrt(1 - zeta^2)),
// ball-ball and ball-mesh alike; the normal dashpot dissipates (1 - e^2) of
// the impact energy. The mesh impact lands on the diagonal shared by the two
// triangles of the floor, so it also checks that the face acts once.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/energy.hpp"
#include "fixtures.hpp"

namespace millsim::test {
namespace {

struct Impact {
  double restitution, duration, dissipated_normal, energy_in;
};

Impact simulate(bool on_mesh, double zeta, CollisionBackend backend, double dt_fraction) {
  const double r = 0.025, mass = 0.05, v0 = 0.5;
  ModelSpec spec;
  spec.pair = pair(1e4, zeta, 0.0);
  spec.gravity = Vec3::Zero();
  spec.dt_fraction = dt_fraction;
  spec.backend = backend;
  std::vector<Vec3> x;
  if (on_mesh) {
    spec.bodies = {sphere(r, mass)};
    spec.parts = {floor_mesh(0.5)};
    x = {Vec3(0.1, r + 1e-4, 0.1)};  // above the diagonal x = z of the two-triangle floor
  } else {
    spec.bodies = {sphere(r, mass), sphere(r, mass)};
    x = {Vec3(-r - 1e-4, 0, 0), Vec3(r + 1e-4, 0, 0)};
  }
  const MillModel m = make_model(spec);
  MillState s = state_at(m, x);
  s.time = 0;
  if (on_mesh) {
    s.v[0] = Vec3(0, -v0, 0);
  } else {
    s.v[0] = Vec3(v0, 0, 0);
    s.v[1] = Vec3(-v0, 0, 0);
  }
  const double e_in = kinetic_translational(m, s);
  Workspace ws(m);
  int in_contact = 0;
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    step(m, s, ws);
    if (!s.contacts.empty()) {
      EXPECT_EQ(s.contacts.size(), 1u) << "one touching pair, one contact";
      ++in_contact;
      touched = true;
    } else if (touched) {
      break;
    }
  }
  const double v_after = on_mesh ? s.v[0].y() : s.v[1].x() - s.v[0].x();
  const double v_before = on_mesh ? -v0 : -2 * v0;
  return Impact{-v_after / v_before, in_contact * m.dt, s.energy.diss_n, e_in};
}

class NormalImpact : public ::testing::TestWithParam<std::tuple<bool, double, CollisionBackend>> {};

TEST_P(NormalImpact, RestitutionDurationAndDissipationMatchTheAnalyticLaw) {
  const auto [on_mesh, zeta, backend] = GetParam();
  // The duration is counted in steps, so it is checked at t_c/500 (0.2 % resolution);
  // the restitution and dissipation at the default step t_c/50 as well.
  const Impact i = simulate(on_mesh, zeta, backend, 0.002);
  const Impact d = simulate(on_mesh, zeta, backend, 0.02);
  const double e = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  const double m_eff = on_mesh ? 0.05 : 0.025;
  const double tc = M_PI / (std::sqrt(1e4 / m_eff) * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(i.restitution, e, 0.01 * e);
  EXPECT_NEAR(i.duration, tc, 0.02 * tc);
  EXPECT_NEAR(i.dissipated_normal, (1 - e * e) * i.energy_in, 0.01 * i.energy_in + 1e-12);
  // At the default step the contact's start and end fall inside a step, which
  // costs a few per cent (docs/numerics.md); the bound keeps that in view.
  if (zeta <= 0.4) {  // the thesis's range; stronger damping errs more (docs/numerics.md)
    EXPECT_NEAR(d.restitution, e, 0.04 * e) << "at the default step t_c/50";
    EXPECT_NEAR(d.dissipated_normal, (1 - e * e) * d.energy_in, 0.04 * d.energy_in);
  }
}

INSTANTIATE_TEST_SUITE_P(
    BallBallAndBallMesh, NormalImpact,
    ::testing::Combine(::testing::Bool(), ::testing::Values(0.0, 0.1, 0.3, 0.4, 0.5),
                       ::testing::Values(CollisionBackend::Analytic, CollisionBackend::Bullet)));

}  // namespace
}  // namespace millsim::test
