// The Bullet world that owns the bodies (dynamics/bullet_world.hpp):
//  - one btRigidBody per body with its mass and full inertia tensor: the world-frame
//    tensor Bullet holds equals R I_body R^T for the Table 3-2 ball's off-diagonal
//    inertia at a tilted attitude;
//  - the mill parts are kinematic bodies moved by the drive: pose theta(t) and liner
//    velocity omega(t) x r at the contact points, during the ramp as after it;
//  - Bullet integrates: one tick from a known force is v + dt (F/m + g), x + dt v';
//  - the world serialises to Bullet's own .bullet format (double precision header);
//  - the balls' packed update is Bullet's per-body path to the bit: lab-3d's charge,
//    dropped and driven, and its btRigidBodies as Bullet's own calls leave them.
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dynamics/bullet_world.hpp"
#include "dynamics/initial_state.hpp"
#include "fixtures.hpp"
#include "same_run.hpp"
#include "scene/load_scene.hpp"

namespace millsim::test {
namespace {

Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

MillModel ball_and_floor(double ramp) {
  ModelSpec spec;
  BodyModel b = sphere(0.05, 1.1708);
  b.inertia << 0.001377, 0.000003, 0.000001, 0.000003, 0.001377, -0.000001, 0.000001, -0.000001, 0.001387;
  spec.bodies = {b};
  spec.parts = {floor_mesh(0.5)};
  spec.pair = pair(1e5, 0.3, 0.5);
  MillModel m = make_model(spec);
  m.drive.omega = 2.5;
  m.drive.ramp_time = ramp;
  return m;
}

TEST(BulletWorld, EachBodyCarriesItsMassAndFullInertiaTensor) {
  const MillModel m = ball_and_floor(0);
  MillState s = state_at(m, {Vec3(0, 0.2, 0)});
  // A tilted body frame: the state holds the principal frame, q_p = q_body R_bp.
  const Quat body(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  s.q[0] = (body * Quat(m.bodies[0].R_bp)).normalized();
  Workspace ws(m);
  step(m, s, ws);  // the tick hands the state to Bullet
  const btRigidBody& rb = ws.world->body(0);
  EXPECT_DOUBLE_EQ(1.0 / rb.getInvMass(), 1.1708);
  const btMatrix3x3& inv = rb.getInvInertiaTensorWorld();
  Mat3 inv_world;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) inv_world(r, c) = inv[r][c];
  const Mat3 R = (s.q[0] * Quat(m.bodies[0].R_bp.transpose())).toRotationMatrix();  // body -> world, after the step
  const Mat3 expected = R * m.bodies[0].inertia * R.transpose();
  EXPECT_LT((inv_world.inverse() - expected).norm(), 1e-12 * expected.norm());
}

TEST(BulletWorld, TheMillPartsMoveAsTheDriveTurnsThem) {
  const MillModel m = ball_and_floor(1.0);  // a 1 s ramp to 2.5 rad/s
  MillState s = state_at(m, {Vec3(0, 0.2, 0)});
  s.time = 0;
  Workspace ws(m);
  for (double t_end : {0.4, 1.6}) {
    while (s.time < t_end) step(m, s, ws);
    // The last tick posed the part at the time the step started.
    const double t = s.time - m.dt;
    const btRigidBody& part = ws.world->part(0);
    EXPECT_TRUE(part.isKinematicObject());
    btQuaternion q = part.getWorldTransform().getRotation();
    EXPECT_NEAR(std::remainder(2 * std::atan2(q.z(), q.w()) - m.drive.angle_at(t), 2 * M_PI), 0.0, 1e-9) << t;
    const Vec3 r(0.3, -0.1, 0.2);
    const Vec3 v = eig(part.getVelocityInLocalPoint(btVector3(r.x(), r.y(), r.z())));
    EXPECT_LT((v - Vec3(0, 0, m.drive.omega_at(t)).cross(r)).norm(), 1e-12) << t;
  }
}

TEST(BulletWorld, OneTickIsSemiImplicitEulerOnTheForce) {
  ModelSpec spec;
  spec.bodies = {sphere(0.025, 0.0438)};
  spec.pair = pair(1e5, 0.3, 0.5);
  const MillModel m = make_model(spec);
  MillState s = state_at(m, {Vec3(0.1, 0.2, 0.3)});
  s.v[0] = Vec3(0.5, -0.2, 0.1);
  s.w[0] = Vec3(3, -4, 5);
  Workspace ws(m);
  const Vec3 x0 = s.x[0], v0 = s.v[0], w0 = s.w[0];
  step(m, s, ws);  // free flight: only the weight
  const Vec3 v1 = v0 + m.dt * m.gravity;
  EXPECT_LT((s.v[0] - v1).norm(), 1e-15);
  EXPECT_LT((s.x[0] - (x0 + m.dt * v1)).norm(), 1e-15);
  EXPECT_LT((s.w[0] - w0).norm(), 1e-12);
  const double turned = 2 * std::acos(std::min(1.0, std::abs(s.q[0].w())));
  EXPECT_NEAR(turned, w0.norm() * m.dt, 1e-12);
}

TEST(BulletWorld, TheWorldSerialisesToBulletsFormat) {
  const MillModel m = ball_and_floor(0);
  MillState s = state_at(m, {Vec3(0, 0.2, 0)});
  Workspace ws(m);
  step(m, s, ws);
  const auto path = std::filesystem::temp_directory_path() / ("millsim-world-" + std::to_string(::getpid()) + ".bullet");
  ws.world->serialize(path.string());
  std::ifstream in(path, std::ios::binary);
  std::string head(7, '\0');
  in.read(head.data(), 7);
  EXPECT_EQ(head, "BULLETd");  // 'd': double precision
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  std::filesystem::remove(path);
  EXPECT_THROW(ws.world->serialize("/nonexistent-dir/w.bullet"), std::runtime_error);
}

using test::same_bytes;  // the vectors' (same_run.hpp), beside this overload
bool same_bytes(const btVector3& a, const btVector3& b) { return std::memcmp(&a, &b, 3 * sizeof(btScalar)) == 0; }

TEST(BulletWorld, ThePackedBallUpdateIsBulletsToTheBit) {
  const std::string path = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-3d.toml";
  const std::vector<std::string> over = {"simulation.settle_time=0.05", "drive.ramp_time=0"};
  const MillModel packed = load_scene(path, over);
  std::vector<std::string> calls_over = over;
  calls_over.push_back("simulation.ball_update=\"bullet\"");
  const MillModel calls = load_scene(path, calls_over);
  ASSERT_EQ(packed.ball_update, BallUpdate::Packed);
  ASSERT_EQ(calls.ball_update, BallUpdate::BulletCalls);
  MillState a = initial_state(packed), b = initial_state(calls);
  Workspace wa(packed), wb(calls);
  // Lattice fall, landing and the drive (2,000 steps); halfway, a ball is moved and
  // spun from outside, as a test or a start file does, which both paths must take up.
  for (int k = 0; k < 2000; ++k) {
    if (k == 1000) {
      for (MillState* s : {&a, &b}) {
        s->x[7] += Vec3(0, 0.01, 0);
        s->q[7] = (Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())) * s->q[7]).normalized();
        s->w[7] = Vec3(40, -3, 2);
      }
    }
    step(packed, a, wa);
    step(calls, b, wb);
  }
  EXPECT_GT(a.contacts.size(), 1000u);
  EXPECT_TRUE(same_bytes(a.x, b.x));
  EXPECT_TRUE(same_bytes(a.v, b.v));
  EXPECT_TRUE(same_bytes(a.w, b.w));
  EXPECT_TRUE(same_bytes(a.q, b.q));
  EXPECT_EQ(a.energy.kick, b.energy.kick);
  // The btRigidBodies behind the packed update hold what Bullet's own calls left.
  for (int i : {0, 7, static_cast<int>(packed.bodies.size()) - 1}) {
    const btRigidBody& ra = wa.world->body(i);
    const btRigidBody& rb = wb.world->body(i);
    EXPECT_TRUE(same_bytes(ra.getWorldTransform().getOrigin(), rb.getWorldTransform().getOrigin())) << i;
    for (int r = 0; r < 3; ++r) {
      EXPECT_TRUE(same_bytes(ra.getWorldTransform().getBasis()[r], rb.getWorldTransform().getBasis()[r])) << i;
      EXPECT_TRUE(same_bytes(ra.getInvInertiaTensorWorld()[r], rb.getInvInertiaTensorWorld()[r])) << i;
    }
    EXPECT_TRUE(same_bytes(ra.getLinearVelocity(), rb.getLinearVelocity())) << i;
    EXPECT_TRUE(same_bytes(ra.getAngularVelocity(), rb.getAngularVelocity())) << i;
  }
}

}  // namespace
}  // namespace millsim::test
