// Bullet's full pipeline for any body shape (cylinders of the 2D mill, mixed
// charges): dynamic-tree broadphase, GJK/EPA narrowphase, BVH midphase for the
// mill mesh. Only collision detection is used; Bullet's solver never runs.
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include "collision/detector.hpp"
#include "collision/mesh_bvh.hpp"


namespace millsim {
namespace {

btTransform to_bt(const Vec3& x, const Mat3& R) {
  btMatrix3x3 b(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(b, btVector3(x.x(), x.y(), x.z()));
}

Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

class BulletDetector final : public CollisionDetector {
 public:
  explicit BulletDetector(const MillModel& m) {
    // At the 5 cm scale of the lab charge Bullet's metre-scale defaults pad every
    // box by 5 cm (notes/bullet-at-dem-scale.md); keep the padding well below a radius.
    double rmin = 1e9;
    for (const auto& b : m.bodies) rmin = std::min(rmin, b.radius);
    gDbvtMargin = btScalar(0.05 * rmin);
    gContactBreakingThreshold = btScalar(0.02 * rmin);
    config_ = std::make_unique<btDefaultCollisionConfiguration>();
    // Several points per convex pair in one step: a cylinder lying on a face touches along a line.
    config_->setConvexConvexMultipointIterations(3, 3);
    config_->setPlaneConvexMultipointIterations(3, 3);
    dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    world_ = std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(), config_.get());

    for (int i = 0; i < m.body_count(); ++i) {
      const BodyModel& b = m.bodies[i];
      std::unique_ptr<btConvexShape> shape;
      if (b.shape == Shape::Sphere) {
        shape = std::make_unique<btSphereShape>(b.radius);
      } else {
        shape = std::make_unique<btCylinderShape>(btVector3(b.radius, 0.5 * b.length, b.radius));
        shape->setMargin(btScalar(0.04 * b.radius));
      }
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(shape.get());
      obj->setUserIndex(i);
      world_->addCollisionObject(obj.get());
      shapes_.push_back(std::move(shape));
      objects_.push_back(std::move(obj));
    }
    for (std::size_t p = 0; p < m.parts.size(); ++p) {
      meshes_.push_back(std::make_unique<MeshBvh>(m.parts[p].mesh));
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(meshes_.back()->shape());
      obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT | btCollisionObject::CF_KINEMATIC_OBJECT);
      obj->setUserIndex(-1 - static_cast<int>(p));
      world_->addCollisionObject(obj.get());
      mesh_objects_.push_back(std::move(obj));
    }
  }

  ~BulletDetector() override {
    for (auto& o : objects_) world_->removeCollisionObject(o.get());
    for (auto& o : mesh_objects_) world_->removeCollisionObject(o.get());
  }

  void detect(const MillModel& m, const MillState& s, std::vector<RawContact>& out) override {
    for (int i = 0; i < m.body_count(); ++i) {
      const Mat3 R = s.q[i].toRotationMatrix() * m.bodies[i].R_bp.transpose();
      objects_[i]->setWorldTransform(to_bt(s.x[i], R));
    }
    const Mat3 Rm = Eigen::AngleAxisd(s.mill_angle, Vec3::UnitZ()).toRotationMatrix();
    for (auto& o : mesh_objects_) o->setWorldTransform(to_bt(Vec3::Zero(), Rm));
    // Points from earlier steps would lag the geometry: start every step afresh.
    for (int k = 0; k < dispatcher_->getNumManifolds(); ++k)
      dispatcher_->getManifoldByIndexInternal(k)->clearManifold();
    world_->performDiscreteCollisionDetection();

    for (int k = 0; k < dispatcher_->getNumManifolds(); ++k) {
      const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(k);
      const int i0 = man->getBody0()->getUserIndex(), i1 = man->getBody1()->getUserIndex();
      // a is the body with the smaller index; a mesh part is always b.
      const bool swap = (i0 < 0) || (i1 >= 0 && i1 < i0);
      const int a = swap ? i1 : i0, b = swap ? i0 : i1;
      for (int c = 0; c < man->getNumContacts(); ++c) {
        const btManifoldPoint& pt = man->getContactPoint(c);
        if (pt.getDistance() >= 0) continue;
        // normalWorldOnB points from body1 towards body0.
        const Vec3 n = swap ? Vec3(-from_bt(pt.m_normalWorldOnB)) : from_bt(pt.m_normalWorldOnB);
        const Vec3 on1 = from_bt(pt.getPositionWorldOnB());
        const Vec3 on0 = from_bt(pt.getPositionWorldOnA());
        Vec3 point = 0.5 * (on0 + on1);
        if (b < 0) point = swap ? on0 : on1;  // the mesh is rigid: the contact sits on its surface
        out.push_back(RawContact{a, b, point, n, -static_cast<double>(pt.getDistance())});
      }
    }
  }

 private:
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::vector<std::unique_ptr<btConvexShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<std::unique_ptr<MeshBvh>> meshes_;
  std::vector<std::unique_ptr<btCollisionObject>> mesh_objects_;
};

}  // namespace

std::unique_ptr<CollisionDetector> make_bullet_detector(const MillModel& m) {
  return std::make_unique<BulletDetector>(m);
}

}  // namespace millsim
