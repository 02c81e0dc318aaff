// The analytic backend on the 2D charge's cylinders. A cylinder lying on a flat
// face touches along a line (Bullet's GJK manifolds fail this test: they rock it
// from end to end); the contact layer must act once, at the middle of the line:
// the cylinder then rests level, carries its weight, and does not rock.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace millsim::test {
namespace {

TEST(CylinderContact, LyingCylinderActsOnceAtTheMiddleOfItsLineContact) {
  const double r = 0.0575, L = 0.092, mass = 0.4843, g = 9.81;
  ModelSpec spec;
  spec.bodies = {cylinder(r, L, mass)};
  spec.parts = {floor_mesh(0.5, 4)};
  spec.pair = pair(1e4, 0.4, 0.35);
  spec.backend = CollisionBackend::Analytic;
  const MillModel m = make_model(spec);
  // Lying with its axis (body y) along world z, resting on the floor, off the grid lines.
  MillState s = state_at(m, {Vec3(0.03, r - mass * g / 1e4, 0.07)});
  Workspace ws(m);
  ws.keep_loads = true;
  double fy = 0, offset_max = 0, w_max = 0;
  int n = 0, multi = 0;
  while (s.time < 1.0) {
    step(m, s, ws);
    if (s.contacts.size() != 1) ++multi;
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const Contact& c = s.contacts[k];
      fy += ws.load[k].force.dot(c.normal) * c.normal.y();  // the normal force's part
      offset_max = std::max(offset_max, std::abs(c.point.z() - s.x[0].z()));
    }
    w_max = std::max(w_max, s.w[0].norm());
    ++n;
  }
  EXPECT_EQ(multi, 0) << "steps with other than one contact";
  EXPECT_NEAR(fy / n, mass * g, 0.005 * mass * g);
  EXPECT_LT(offset_max, 0.1 * L) << "contact point along the axis, from the centre [m]";
  EXPECT_LT(w_max, 0.05) << "rad/s: a level cylinder must not rock";
  const Vec3 axis = s.q[0] * (m.bodies[0].R_bp.transpose() * Vec3::UnitY());
  EXPECT_GT(std::abs(axis.z()), 0.9999) << "still lying along z";
}

TEST(CylinderContact, TwoCylindersSideBySideGiveOneContactAlongTheNormal) {
  const double r = 0.0575, L = 0.092, mass = 0.4843;
  ModelSpec spec;
  spec.bodies = {cylinder(r, L, mass), cylinder(r, L, mass)};
  spec.pair = pair(1e4, 0.0, 0.0);
  spec.gravity = Vec3::Zero();
  spec.backend = CollisionBackend::Analytic;
  const MillModel m = make_model(spec);
  const double gap = 0.002;  // overlap 2 mm
  MillState s = state_at(m, {Vec3(-r + gap / 2, 0, 0), Vec3(r - gap / 2, 0, 0)});
  Workspace ws(m);
  ws.keep_loads = true;
  step(m, s, ws);
  ASSERT_EQ(s.contacts.size(), 1u);
  const Contact& c = s.contacts[0];
  EXPECT_NEAR(c.delta, gap, 0.05 * gap);
  EXPECT_NEAR(std::abs(c.normal.x()), 1.0, 1e-6);
  EXPECT_LT(std::abs(c.point.z()), 0.1 * L) << "the middle of the line contact";
  EXPECT_NEAR(ws.load[0].force.dot(c.normal), 1e4 * gap, 0.05 * 1e4 * gap);
}

}  // namespace
}  // namespace millsim::test
