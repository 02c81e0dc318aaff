#pragma once
// The Bullet dynamics world that owns and integrates the bodies: one btRigidBody
// per charge and instrumented body (mass, principal moments, the principal frame
// as its body frame), and one kinematic btRigidBody per mill part, moved by a
// motion state from the drive. Bullet's own contact response never runs: the
// project's contact layer is the world's pre-tick callback (docs/bullet.md).
//
// MillState stays the state of record (checkpoints, output, tests write it): a
// tick takes from it what changed outside the world and writes the result to it.
#include <memory>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "model/state.hpp"

class btRigidBody;

namespace millsim {

class BulletWorld {
 public:
  using PreTick = void (*)(void* user);

  explicit BulletWorld(const MillModel& m);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // One internal tick of m.dt from the state s: bodies whose state was changed
  // outside the world since the last tick take it from s; Bullet calls
  // pre_tick(user) (the contact layer, which fills force and moment), then
  // integrates every body; s then holds the new poses and velocities.
  void tick(const MillModel& m, MillState& s, PreTick pre_tick, void* user);

  // What the contact layer hands each body for the tick (N, N m, world, one per body),
  // without its weight, which Bullet adds from its gravity. The caller's arrays, read
  // in place (a copy was 48 bytes a body written and read again each tick).
  const Vec3* force = nullptr;
  const Vec3* moment = nullptr;

  // Writes the world (bodies, shapes, the mill's kinematic parts) in Bullet's own
  // .bullet format, readable by btBulletWorldImporter; throws std::runtime_error on failure.
  void serialize(const std::string& path) const;

  btRigidBody& body(int i);
  btRigidBody& part(int p);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millsim
