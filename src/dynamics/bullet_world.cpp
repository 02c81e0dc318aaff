#include "dynamics/bullet_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <limits>
#include <stdexcept>

#include "collision/bullet_convert.hpp"
#include "collision/mesh_bvh.hpp"
#include "core/parallel.hpp"
#include "dynamics/ball_lanes.hpp"
#include "dynamics/rigid_rotation.hpp"
#include "io/atomic_text.hpp"

namespace millsim {
namespace {

// What the contact layer hands the bodies for one tick, and where the tick's
// result goes: read and written inside Bullet's own passes over the bodies, so
// that each 1.3 kB btRigidBody is visited twice a tick rather than five times.
struct TickIo {
  const Vec3* force = nullptr;   // N, world, per body
  const Vec3* moment = nullptr;  // N m, world, per body
  MillState* state = nullptr;
  btVector3 gravity;              // m/s^2: a body's weight is weight(i), its mass times this
  std::vector<Vec3> principal;    // kg m^2, per body
  std::vector<char> split;        // per body: asymmetric, turned by the splitting
  std::vector<char> isotropic;    // per body: equal principal moments (a ball)
  bool planar = false;
  int threads = 1;
  // The state as the last tick wrote it: a tick hands Bullet only the bodies whose
  // state someone else changed since (a test, a start file), so a plain run never
  // round-trips an attitude through a quaternion. A packed ball keeps only last_x (its
  // attitude is told by orn0, its velocities live in the state: update_balls).
  std::vector<Vec3> last_x, last_v, last_w;
  std::vector<Quat> last_q;

  // The balls' packed copy of the btRigidBody fields a tick reads (BallUpdate).
  std::vector<char> packed;          // per body: updated from the packed copy
  std::vector<btQuaternion> turn;    // the attitude m_worldTransform's basis is made from
  std::vector<btQuaternion> orn0;    // that basis as a quaternion (getRotation)
  // What a tick reads of a body and does not change, in one 88-byte record: a
  // btMatrix3x3 is 96 bytes (each row padded to four), and a weight kept as a
  // btVector3 another 32, against the 8 of its mass.
  struct Constants {
    double inv_inertia[9];  // m_invInertiaTensorWorld, row by row (a ball's: set with its pose)
    btScalar inv_mass;      // m_inverseMass
    double mass;            // kg
  };
  std::vector<Constants> constants;
  bool mirror_stale = false;  // the btRigidBodies lag the packed copy

  // mass g, component by component: the products Eigen's b.mass * gravity forms.
  btVector3 weight(std::size_t i) const { return constants[i].mass * gravity; }
  void set_inv_inertia(std::size_t i, const btMatrix3x3& M) {
    double* d = constants[i].inv_inertia;
    for (int r = 0; r < 3; ++r) d[3 * r] = M[r].x(), d[3 * r + 1] = M[r].y(), d[3 * r + 2] = M[r].z();
  }

  // Body i takes the state's pose and velocities if they are not the ones it wrote.
  void take_changes(btRigidBody& b, std::size_t i) const {
    const MillState& s = *state;
    const bool same_pose = s.x[i] == last_x[i] && s.q[i].coeffs() == last_q[i].coeffs();
    if (same_pose && s.v[i] == last_v[i] && s.w[i] == last_w[i]) return;
    if (!same_pose) b.setCenterOfMassTransform(btTransform(to_bt(s.q[i]), to_bt(s.x[i])));
    b.setLinearVelocity(to_bt(s.v[i]));
    b.setAngularVelocity(to_bt(s.w[i]));
  }
};

// Planar: the body turns about world z at dw_z/dt = M_z / I_zz. Bullet's step adds
// dt I_w^-1 T, so hand it T = I_w e_z M_z / I_zz, whose response is along z alone.
btVector3 planar_torque(const btRigidBody& b, const Vec3& principal, double mz) {
  const btMatrix3x3& R = b.getWorldTransform().getBasis();
  const Vec3 ez_p = from_bt(R.transpose() * btVector3(0, 0, 1));
  const Vec3 iez_p = principal.cwiseProduct(ez_p);
  return R * to_bt(Vec3(iez_p * (mz / ez_p.dot(iez_p))));
}

// Bullet's x += dt v, q <- exp(dt w) q (predictIntegratedTransform, then the new
// transform) for the balls; an asymmetric body's attitude follows the free rigid body's
// flow instead (rigid_rotation.hpp), which keeps energy and |L| where Bullet's implicit
// gyroscopic step loses them at first order in dt (docs/bullet.md). The new state is
// copied out to the MillState while the body is in cache.
void advance(btRigidBody& b, std::size_t i, btScalar dt, TickIo& io) {
  MillState& s = *io.state;
  const std::vector<Vec3>& principal = io.principal;
  if (io.split[i]) {
    const btTransform& t = b.getCenterOfMassTransform();
    btQuaternion bq;
    t.getBasis().getRotation(bq);
    Quat q = from_bt(bq);
    Vec3 pi = principal[i].cwiseProduct(from_bt(t.getBasis().transpose() * b.getAngularVelocity()));
    free_rotation(principal[i], dt, pi, q);
    const btVector3 x = t.getOrigin() + b.getLinearVelocity() * dt;
    b.proceedToTransform(btTransform(to_bt(q), x));
    b.setAngularVelocity(to_bt(Vec3(q * pi.cwiseQuotient(principal[i]))));
  } else {
    btTransform next;
    b.predictIntegratedTransform(dt, next);
    // A ball's world inertia is the same whatever its attitude: proceedToTransform
    // would only recompute R I R^T (and its interpolation copies, which nothing reads).
    if (io.isotropic[i]) b.setWorldTransform(next);
    else b.proceedToTransform(next);
  }
  const btTransform& t = b.getCenterOfMassTransform();
  s.x[i] = from_bt(t.getOrigin());
  btQuaternion q;
  t.getBasis().getRotation(q);
  s.q[i] = from_bt(q);
  s.v[i] = from_bt(b.getLinearVelocity());
  s.w[i] = from_bt(b.getAngularVelocity());
  if (io.planar && (s.w[i].x() != 0 || s.w[i].y() != 0)) {
    s.w[i].x() = s.w[i].y() = 0;  // rounding in I_w^-1 T, not motion
    b.setAngularVelocity(to_bt(s.w[i]));
  }
  io.last_x[i] = s.x[i];
  io.last_v[i] = s.v[i];
  io.last_q[i] = s.q[i];
  io.last_w[i] = s.w[i];
}

// Up to eight balls' ticks from a packed copy of what Bullet's routines read, in the order they
// read it: applyCentralForce and applyTorque on cleared sums, integrateVelocities
// (btRigidBody.cpp: v += F (1/m dt), w += (I_w^-1 M) dt, the clamp at pi/2 per tick),
// then btTransformUtil::integrateTransform's exponential map (btTransformUtil.h) and the
// basis it makes. The operations are Bullet's, on the same operands, so the bytes are
// the ones Bullet's own per-body path gives (BulletWorld.ThePackedBallUpdateIsBulletsToTheBit).
// Saved: the walk over 1.3 kB btRigidBodies, and integrateTransform's conversion of the
// basis back to the quaternion the last tick already had (orn0 below). Eight balls go
// through the arithmetic side by side (ball_lanes.hpp), the sine and cosine between.
// A ball's world inertia is set when its pose is set (setCenterOfMassTransform's
// updateInertiaTensor) and left as it is after: R I R^T of a ball is I.
void update_balls(btCollisionObject* const* bodies, const std::size_t* idx, int n, btScalar dt, TickIo& io) {
  constexpr int W = BallLanes::W;
  MillState& s = *io.state;
  BallLanes L;
  L.dt = dt;
  L.half_pi = SIMD_HALF_PI;
  L.epsilon = SIMD_EPSILON;
  L.angular_threshold = ANGULAR_MOTION_THRESHOLD;
  // Lanes past n repeat lane 0: every lane then computes ordinary numbers.
  for (int l = 0; l < W; ++l) {
    const std::size_t i = idx[l < n ? l : 0];
    // The attitude the last tick wrote is its basis' quaternion (orn0, read below anyway):
    // a ball keeps no copy of its last attitude or velocities (32 + 48 bytes a tick
    // written for nothing; its velocities are the state's, which it reads and writes).
    if (l < n && (s.x[i] != io.last_x[i] || s.q[i].coeffs() != from_bt(io.orn0[i]).coeffs())) {
      // Posed from outside (the first tick, a test, a start file): Bullet sets the pose
      // and its world inertia, and the packed copy takes both from it.
      btRigidBody& b = *static_cast<btRigidBody*>(bodies[i]);
      b.setCenterOfMassTransform(btTransform(to_bt(s.q[i]), to_bt(s.x[i])));
      b.getWorldTransform().getBasis().getRotation(io.orn0[i]);
      io.set_inv_inertia(i, b.getInvInertiaTensorWorld());
    }
    const TickIo::Constants& c = io.constants[i];
    const btVector3 force = btVector3(0, 0, 0) + (to_bt(io.force[i]) + io.weight(i));
    const btVector3 torque = btVector3(0, 0, 0) + to_bt(io.moment[i]);
    L.fx[l] = force.x(), L.fy[l] = force.y(), L.fz[l] = force.z();
    L.tx[l] = torque.x(), L.ty[l] = torque.y(), L.tz[l] = torque.z();
    L.vx[l] = s.v[i].x(), L.vy[l] = s.v[i].y(), L.vz[l] = s.v[i].z();
    L.wx[l] = s.w[i].x(), L.wy[l] = s.w[i].y(), L.wz[l] = s.w[i].z();
    L.px[l] = s.x[i].x(), L.py[l] = s.x[i].y(), L.pz[l] = s.x[i].z();
    L.im[l] = c.inv_mass;
    const double* M = c.inv_inertia;
    L.i00[l] = M[0], L.i01[l] = M[1], L.i02[l] = M[2];
    L.i10[l] = M[3], L.i11[l] = M[4], L.i12[l] = M[5];
    L.i20[l] = M[6], L.i21[l] = M[7], L.i22[l] = M[8];
    const btQuaternion& o = io.orn0[i];
    L.ox[l] = o.x(), L.oy[l] = o.y(), L.oz[l] = o.z(), L.ow[l] = o.w();
  }
  ball_lanes_velocities(L);
  for (int l = 0; l < W; ++l) {
    if (l >= n) {
      L.sin_v[l] = L.sin_v[0];
      L.cos_v[l] = L.cos_v[0];
    } else if (L.arg_sin[l] == L.arg_cos[l]) {
      // Bullet's 0.5 a dt and a dt 0.5 are one rounding of the same product (halving is
      // exact), so the arguments are equal but where one underflows. glibc's sincos runs
      // the routines sin and cos run (s_sincos.c), so it gives their bits: the sine of
      // its own argument, the cosine of an equal one (cos(-0) = cos(+0)). One reduction
      // of the argument instead of two.
      sincos(L.arg_sin[l], &L.sin_v[l], &L.cos_v[l]);
    } else {
      L.sin_v[l] = btSin(L.arg_sin[l]);
      L.cos_v[l] = btCos(L.arg_cos[l]);
    }
  }
  ball_lanes_attitude(L);
  for (int l = 0; l < n; ++l) {
    const std::size_t i = idx[l];
    if (L.ok[l] != 0) {
      io.turn[i] = btQuaternion(L.qx[l], L.qy[l], L.qz[l], L.qw[l]);
      io.orn0[i] = btQuaternion(L.nx[l], L.ny[l], L.nz[l], L.nw[l]);  // the basis Bullet stores, as the next tick reads it
    }
    s.x[i] = Vec3(L.px[l], L.py[l], L.pz[l]);
    s.q[i] = from_bt(io.orn0[i]);
    s.v[i] = Vec3(L.vx[l], L.vy[l], L.vz[l]);
    s.w[i] = Vec3(L.wx[l], L.wy[l], L.wz[l]);
    io.last_x[i] = s.x[i];
  }
}

// With no constraints and no manifolds, the only job Bullet's discrete world gives
// its solver is the velocity update from the applied forces. The sequential-impulse
// solver does it through its solver-body pool (setup, writeback); this one calls
// Bullet's own routines directly, body by body (docs/bullet.md):
//   btRigidBody::applyCentralForce, applyTorque          (the contact layer's loads, the weight)
//   btRigidBody::computeGyroscopicImpulseImplicit_Body  (gyroscopic = "bullet" only)
//   btRigidBody::integrateVelocities                    (v += dt F/m, w += dt I_w^-1 M)
// and then, while the 1.3 kB body is in cache, its pose (advance): the world's
// integrateTransforms stage, which comes next in Bullet's tick with nothing between
// (no actions, no constraints), would otherwise walk every body a second time.
class BodyUpdate final : public btConstraintSolver {
 public:
  TickIo* io = nullptr;

  btScalar solveGroup(btCollisionObject** bodies, int n, btPersistentManifold**, int, btTypedConstraint**, int,
                      const btContactSolverInfo& info, btIDebugDraw*, btDispatcher*) override {
    const btScalar dt = info.m_timeStep;
    // Each body on its own: any split over threads gives the same bytes.
    for_blocks(static_cast<std::size_t>(n), kBodiesPerBlock, io->threads, [&](std::size_t, std::size_t i0, std::size_t i1) {
      std::size_t balls[BallLanes::W];
      int nb = 0;
      for (std::size_t i = i0; i < i1; ++i) {
        if (io->packed[i]) {
          balls[nb++] = i;
          if (nb == BallLanes::W) update_balls(bodies, balls, nb, dt, *io), nb = 0;
          continue;
        }
        btRigidBody& b = *static_cast<btRigidBody*>(bodies[i]);
        update_velocity(b, i, dt);
        advance(b, i, dt, *io);
      }
      if (nb > 0) update_balls(bodies, balls, nb, dt, *io);
    });
    io->mirror_stale = true;
    return 0;
  }
  void update_velocity(btRigidBody& b, std::size_t i, btScalar dt) const {
    io->take_changes(b, i);
    b.clearForces();
    b.applyCentralForce(to_bt(io->force[i]) + io->weight(i));
    b.applyTorque(io->planar ? planar_torque(b, io->principal[i], io->moment[i].z()) : to_bt(io->moment[i]));
    if (b.getFlags() & BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY) {
      const btVector3 gyro = b.computeGyroscopicImpulseImplicit_Body(dt);
      b.integrateVelocities(dt);
      b.setAngularVelocity(b.getAngularVelocity() + gyro);
    } else {
      b.integrateVelocities(dt);
    }
  }
  void reset() override {}
  btConstraintSolverType getSolverType() const override { return BT_SEQUENTIAL_IMPULSE_SOLVER; }
};

// The world with every stage that would touch contacts switched off: the
// project's detector owns the pairs (no broadphase, no AABB updates, no
// manifolds, no islands); the solver updates each body's velocity and then its
// pose (BodyUpdate).
class MillDynamicsWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  std::vector<btCollisionObject*> dynamic;  // the bodies, in body order

  void updateAabbs() override {}
  void computeOverlappingPairs() override {}
  void performDiscreteCollisionDetection() override {}
  void applyGravity() override {}  // the weight is part of each tick's applied force
  void clearForces() override {}   // BodyUpdate sets each tick's forces afresh
  // Only the mill parts have motion states, and they are read, never written: the
  // stock passes would walk every 1.3 kB body twice a tick to find that out.
  void synchronizeMotionStates() override {}
  std::vector<btRigidBody*> kinematic;  // the mill parts

  // Every object out of the world, the last first. removeRigidBody finds a body in the
  // list of non-static bodies by a linear search from the front: one by one, a charge
  // takes O(N^2) (1.1 s at 100,000 balls). Emptied first, the list has nothing to search.
  void remove_all() {
    m_nonStaticRigidBodies.clear();
    for (int k = getNumCollisionObjects() - 1; k >= 0; --k) removeCollisionObject(m_collisionObjects[k]);
  }

 protected:
  void predictUnconstraintMotion(btScalar) override {}  // only feeds CCD and predictive contacts
  void createPredictiveContacts(btScalar) override {}
  void calculateSimulationIslands() override {}
  void updateActivationState(btScalar) override {}  // bodies never sleep
  void saveKinematicState(btScalar dt) override {
    for (btRigidBody* p : kinematic) p->saveKinematicState(dt);
  }
  void solveConstraints(btContactSolverInfo& info) override {
    if (dynamic.empty()) return;
    getConstraintSolver()->solveGroup(dynamic.data(), static_cast<int>(dynamic.size()), nullptr, 0, nullptr, 0, info,
                                      nullptr, getDispatcher());
  }
  void integrateTransforms(btScalar) override {}  // BodyUpdate has posed each body after its velocity
};

// The drive's pose of the mill at the world's current time; Bullet reads it once a
// tick (saveKinematicState) and differences it into the part's velocity, which the
// pre-tick then replaces by the drive's exact speed.
class DriveMotionState final : public btMotionState {
 public:
  DriveMotionState(const DriveModel& d, const double& t) : drive_(d), time_(t) {}
  void getWorldTransform(btTransform& out) const override {
    out.setIdentity();
    out.setRotation(btQuaternion(btVector3(0, 0, 1), drive_.angle_at(time_)));
  }
  void setWorldTransform(const btTransform&) override {}

 private:
  const DriveModel& drive_;
  const double& time_;
};

// The bodies side by side in one aligned block (a btRigidBody is 1.3 kB): every
// pass of a tick walks them in order, which a heap of scattered bodies defeats.
class BodyBlock {
 public:
  BodyBlock() = default;
  BodyBlock(const BodyBlock&) = delete;
  BodyBlock& operator=(const BodyBlock&) = delete;
  ~BodyBlock() {
    for (std::size_t i = 0; i < n_; ++i) data_[i].~btRigidBody();
    btAlignedFree(data_);
  }
  void reserve(std::size_t cap) {
    data_ = static_cast<btRigidBody*>(btAlignedAlloc(static_cast<int>(sizeof(btRigidBody) * std::max<std::size_t>(cap, 1)), 64));
    cap_ = cap;
  }
  btRigidBody* emplace(const btRigidBody::btRigidBodyConstructionInfo& info) {
    if (n_ == cap_) throw std::logic_error("BodyBlock: more bodies than reserved");
    return new (data_ + n_++) btRigidBody(info);
  }
  btRigidBody* operator[](std::size_t i) const { return data_ + i; }
  std::size_t size() const { return n_; }

 private:
  btRigidBody* data_ = nullptr;
  std::size_t n_ = 0, cap_ = 0;
};

}  // namespace

struct BulletWorld::Impl {
  Impl(const DriveModel& d, std::size_t objects) : broadphase(static_cast<int>(objects)), motion(d, time) {}
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  // The broadphase never pairs a body (group and mask 0, below): it only holds a proxy
  // for each. A dynamic tree would insert each new body's box beside the others, and
  // bodies are added before they are placed, all at one point: the tree degenerates
  // into a chain, O(N^2), minutes at 100,000 balls. The simple broadphase appends.
  btSimpleBroadphase broadphase;
  BodyUpdate solver;
  MillDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  BodyBlock bodies;
  std::vector<std::unique_ptr<MeshBvh>> meshes;
  double time = 0;
  DriveMotionState motion;  // every part turns with the drive
  std::vector<std::unique_ptr<btRigidBody>> parts;
  TickIo io;
  double omega = 0;
  PreTick pre = nullptr;
  void* user = nullptr;

  void sync_mirror();

  static void on_pre_tick(btDynamicsWorld* w, btScalar) {
    auto* self = static_cast<Impl*>(w->getWorldUserInfo());
    // saveKinematicState has just set each part's velocity from two poses; the
    // liner moves at the drive's speed of this instant.
    for (auto& p : self->parts) {
      p->setAngularVelocity(btVector3(0, 0, self->omega));
      p->setLinearVelocity(btVector3(0, 0, 0));
    }
    if (self->pre) self->pre(self->user);
  }
};

BulletWorld::BulletWorld(const MillModel& m) : impl_(std::make_unique<Impl>(m.drive, m.bodies.size() + m.parts.size() + 1)) {
  Impl& w = *impl_;
  w.world.setGravity(to_bt(m.gravity));
  w.world.setWorldUserInfo(&w);
  w.world.setInternalTickCallback(&Impl::on_pre_tick, &w, true);
  w.solver.io = &w.io;
  w.bodies.reserve(m.bodies.size());
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const BodyModel& b = m.bodies[i];
    // The body frame in Bullet is the principal frame, so its inertia is diagonal.
    // Alike bodies (the charge) share one shape.
    std::unique_ptr<btCollisionShape> shape;
    if (i > 0 && b.same_geometry(m.bodies[i - 1])) {
      // the last shape made
    } else if (b.shape == Shape::Sphere) {
      shape = std::make_unique<btSphereShape>(b.radius);
    } else if (b.shape == Shape::Hull) {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vec3& p : *b.hull) hull->addPoint(to_bt(Vec3(b.R_bp.transpose() * p)), false);  // principal frame
      hull->recalcLocalAabb();
      shape = std::move(hull);
    } else {
      auto cyl = std::make_unique<btCylinderShape>(btVector3(b.radius, 0.5 * b.length, b.radius));
      auto compound = std::make_unique<btCompoundShape>(false, 1);
      compound->addChildShape(to_bt(Vec3::Zero(), b.R_bp.transpose()), cyl.get());  // body -> principal frame
      w.shapes.push_back(std::move(cyl));
      shape = std::move(compound);
    }
    if (shape) w.shapes.push_back(std::move(shape));
    btRigidBody::btRigidBodyConstructionInfo info(b.mass, nullptr, w.shapes.back().get(), to_bt(b.principal));
    info.m_friction = info.m_rollingFriction = info.m_spinningFriction = info.m_restitution = 0;
    btRigidBody* body = w.bodies.emplace(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setSleepingThresholds(0, 0);
    body->setUserIndex(static_cast<int>(w.bodies.size()) - 1);
    // Only an asymmetric body has a gyroscopic term; in planar mode the constraint
    // takes it (each body turns about the world z axis only).
    const bool gyroscopic = !m.planar && !b.isotropic();
    const bool bullet_gyro = gyroscopic && m.gyroscopic == GyroscopicStep::BulletImplicit;
    body->setFlags(bullet_gyro ? BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY : 0);
    if (m.planar) body->setLinearFactor(btVector3(1, 1, 0));
    // Group and mask 0: the broadphase never pairs a body; the project's detector does.
    w.world.addRigidBody(body, 0, 0);
    w.world.dynamic.push_back(body);
    w.io.split.push_back(gyroscopic && !bullet_gyro);
    w.io.isotropic.push_back(b.isotropic());
    w.io.principal.push_back(b.principal);
  }
  w.io.gravity = to_bt(m.gravity);
  w.io.planar = m.planar;
  w.io.threads = m.threads;
  // Balls take the packed update unless the scene asks for Bullet's own per-body calls;
  // planar balls keep those (their velocities are projected after the update).
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const btRigidBody& b = *w.bodies[i];
    w.io.packed.push_back(m.ball_update == BallUpdate::Packed && w.io.isotropic[i] && !m.planar);
    w.io.constants.push_back({{}, b.getInvMass(), m.bodies[i].mass});
  }
  w.io.turn.resize(m.bodies.size());
  w.io.orn0.resize(m.bodies.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.io.last_x.assign(m.bodies.size(), Vec3::Constant(nan));
  w.io.last_v = w.io.last_w = w.io.last_x;
  w.io.last_q.assign(m.bodies.size(), Quat(nan, nan, nan, nan));
  for (std::size_t p = 0; p < m.parts.size(); ++p) {
    w.meshes.push_back(std::make_unique<MeshBvh>(m.parts[p].mesh));
    btRigidBody::btRigidBodyConstructionInfo info(0, &w.motion, w.meshes.back()->shape());
    auto part = std::make_unique<btRigidBody>(info);
    part->setCollisionFlags(part->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    part->setActivationState(DISABLE_DEACTIVATION);
    part->setUserIndex(-1 - static_cast<int>(p));
    w.world.addRigidBody(part.get(), 0, 0);
    w.world.kinematic.push_back(part.get());
    w.parts.push_back(std::move(part));
  }
}

// The bodies and parts go before the world that holds them (the members' order).
BulletWorld::~BulletWorld() { impl_->world.remove_all(); }

void BulletWorld::tick(const MillModel& m, MillState& s, PreTick pre_tick, void* user) {
  Impl& w = *impl_;
  w.time = s.time;
  w.omega = m.drive.omega_at(s.time);
  w.pre = pre_tick;
  w.user = user;
  if (!force || !moment) throw std::logic_error("BulletWorld::tick: no force and moment arrays handed over");
  w.io.force = force;
  w.io.moment = moment;
  w.io.state = &s;
  w.world.stepSimulation(m.dt, 0);  // one internal tick of exactly dt
  w.pre = nullptr;
}

// The packed balls' btRigidBodies take the pose and velocities the packed update
// holds (their world inertia is already the one it uses): what Bullet's own per-body
// path would have left in them. A packed ball's velocities live in the state alone
// (the update reads them from it and writes them to it), so they come from there.
void BulletWorld::Impl::sync_mirror() {
  if (!io.mirror_stale) return;
  const MillState& s = *io.state;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!io.packed[i]) continue;
    btRigidBody& b = *bodies[i];
    b.setWorldTransform(btTransform(btMatrix3x3(io.turn[i]), to_bt(io.last_x[i])));
    b.setLinearVelocity(to_bt(s.v[i]));
    b.setAngularVelocity(to_bt(s.w[i]));
  }
  io.mirror_stale = false;
}

void BulletWorld::serialize(const std::string& path) const {
  impl_->sync_mirror();
  btDefaultSerializer ser;
  impl_->world.serialize(&ser);
  // The bytes as they are; the writer renames a complete temporary into place.
  io::write_text_atomically(path, std::string(reinterpret_cast<const char*>(ser.getBufferPointer()),
                                              static_cast<std::size_t>(ser.getCurrentBufferSize())));
}

btRigidBody& BulletWorld::body(int i) {
  impl_->sync_mirror();
  return *impl_->bodies[i];
}
btRigidBody& BulletWorld::part(int p) { return *impl_->parts[p]; }

}  // namespace millsim
