// Claim: a contact's tangential spring belongs to that contact alone. A ball
// loaded along a crease between two facets 8 deg apart first touches one
// facet, builds a spring there, then settles into the crease and touches the
// other: the new contact must start from zero, not copy its neighbour's spring
// (which doubled the tangential force when history was matched by a fixed
// 10 deg window, many contacts to one entry).
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/stages.hpp"
#include "fixtures.hpp"

namespace millsim::test {
namespace {

// Two facets meeting along the z axis, rising at +-4 deg from it: normals
// (-+sin 4, cos 4, 0), 8 deg apart.
TriangleMesh crease(double half_angle) {
  const double t = std::tan(half_angle);
  TriangleMesh m;
  m.vertices = {Vec3(0, 0, -1), Vec3(1, t, -1), Vec3(1, t, 1), Vec3(0, 0, 1), Vec3(-1, t, -1), Vec3(-1, t, 1)};
  m.triangles = {{0, 3, 1}, {1, 3, 2}, {0, 4, 3}, {4, 5, 3}};
  return m;
}

struct Crease {
  double R = 0.05, delta = 2e-4, vz = 0.01, a = 4 * M_PI / 180;
  MillModel m;
  MillState s;
  Workspace ws;
  explicit Crease(double merge_deg)
      : m(build(merge_deg)), s(state_at(m, {Vec3::Zero()})), ws(m) {
    ws.keep_loads = true;  // the test reads each contact's loads
  }
  static MillModel build(double merge_deg) {
    ModelSpec spec;
    spec.bodies = {sphere(0.05, 1.0)};
    spec.parts = {crease(4 * M_PI / 180)};
    spec.pair = pair(1e4, 0.3, 10.0);  // mu = 10: the springs stick
    spec.gravity = Vec3::Zero();
    MillModel m = make_model(spec);
    m.merge_cos = std::cos(merge_deg * M_PI / 180);
    return m;
  }
  // One force evaluation with the ball's centre at c moving along the crease.
  void at(const Vec3& c) {
    s.x[0] = c;
    s.v[0] = Vec3(0, 0, vz);
    detect_contacts(m, s, ws);
    compute_contact_forces(m, s, ws);
  }
  // On facet A (x > 0) only, overlapping it by delta.
  Vec3 on_a() const {
    const Vec3 na(-std::sin(a), std::cos(a), 0), p(0.02, 0.02 * std::tan(a), 0);
    return p + (R - delta) * na;
  }
  // In the crease, overlapping both facets by delta.
  Vec3 in_crease() const { return Vec3(0, (R - delta) / std::cos(a), 0); }
};

class CreaseHistory : public ::testing::TestWithParam<double> {};

TEST_P(CreaseHistory, TheNewContactStartsWithoutItsNeighboursSpring) {
  Crease c(GetParam());
  const int loading = 20;
  for (int i = 0; i < loading; ++i) c.at(c.on_a());
  ASSERT_EQ(c.s.contacts.size(), 1u);
  c.at(c.in_crease());
  ASSERT_EQ(c.s.contacts.size(), 2u) << "two facets 8 deg apart are two contacts at this merge angle";
  const double kt = 1e4, dt = c.m.dt;
  // Facet A's spring has had loading + 1 steps of v_z dt, facet B's one.
  double xi_a = 0, xi_b = 0;
  const HistoryTable& t = c.s.history;
  for (std::size_t e = t.start[0]; e < static_cast<std::size_t>(t.start[1]); ++e) {
    if (t.normal(e).x() < 0) xi_a = t.entry(e).h.xi.norm();
    else xi_b = t.entry(e).h.xi.norm();
  }
  EXPECT_NEAR(xi_a, (loading + 1) * c.vz * dt, 1e-12);
  EXPECT_NEAR(xi_b, c.vz * dt, 1e-12);
  double ft = 0;
  // The facets' normals lie in the x-y plane, so a contact's force along z is its tangential part.
  for (const auto& l : c.ws.load) ft += l.force.z();
  const double dash = c.ws.load[0].force.z() + kt * xi_a;  // -c_t v_t, the same at both
  EXPECT_NEAR(ft, -kt * (xi_a + xi_b) + 2 * dash, 1e-9);
  EXPECT_NEAR(-kt * (xi_a + xi_b), -kt * (loading + 2) * c.vz * dt, 1e-9);
}

// The default merge angle (5 deg) and the widest one that still keeps 8 deg apart (7 deg).
INSTANTIATE_TEST_SUITE_P(MergeAngles, CreaseHistory, ::testing::Values(5.0, 7.0));

TEST(ContactHistory, WindowFollowsTheMergeAngle) {
  Crease narrow(5.0), wide(30.0);
  EXPECT_NEAR(history_window_cos(narrow.m), std::cos(5 * M_PI / 180), 1e-15);
  EXPECT_NEAR(history_window_cos(wide.m), std::cos(30 * M_PI / 180), 1e-15);
  // At 30 deg the two facets merge into one contact, which keeps the loaded spring.
  for (int i = 0; i < 20; ++i) wide.at(wide.on_a());
  wide.at(wide.in_crease());
  ASSERT_EQ(wide.s.contacts.size(), 1u);
  EXPECT_NEAR(wide.s.history.of(0)[0].h.xi.norm(), 21 * wide.vz * wide.m.dt, 1e-12);
}

}  // namespace
}  // namespace millsim::test
