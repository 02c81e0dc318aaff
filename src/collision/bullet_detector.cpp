// Bullet's full pipeline for any body shape (cylinders of the 2D mill, mixed
// charges): dynamic-tree broadphase, GJK/EPA narrowphase, BVH midphase for the
// mill mesh. Only collision detection is used; Bullet's solver never runs.
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>

#include "collision/bullet_convert.hpp"
#include "collision/detector.hpp"
#include "collision/mesh_bvh.hpp"


namespace millsim {

// Bullet grows a hull by its margin: a fraction of its bounding radius (docs/bullet.md).
constexpr double kHullMargin = 0.002;

namespace {


// The points of one triangle clipped against a hull (Bullet's clipFaceAgainstHull).
struct ClipPoints final : btDiscreteCollisionDetectorInterface::Result {
  std::vector<std::pair<Vec3, double>> points;  // on the triangle, world; depth > 0
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3&, const btVector3& p, btScalar depth) override {
    if (depth < 0) points.emplace_back(from_bt(p), -static_cast<double>(depth));
  }
};

// Hull against one mesh part: every triangle near the hull is clipped against it
// with the triangle's own normal as the separating axis (mesh walls are one-sided),
// and each clipped polygon's points carry depth x polygon area / points, so that the
// merged contact sits at the overlap's centre. Bullet's own convex-concave path keeps
// four points for the whole part, which leaves a cube on a split floor lopsided.
struct HullAgainstMesh final : btTriangleCallback {
  const btConvexPolyhedron* hull = nullptr;
  btTransform body;    // world
  Mat3 Rm;             // mill frame -> world
  Vec3 centre;         // m, world
  double reach = 0;    // m, deepest overlap believed (a bounding radius)
  const std::vector<Vec3>* normals = nullptr;  // mill frame, per triangle
  const std::vector<Vec3>* points = nullptr;   // the hull's vertices, body frame about the centre
  Mat3 R;                                      // body frame -> world
  int a = 0, b = 0;
  std::vector<RawContact>* out = nullptr;
  ClipPoints clip;
  btVertexArray face, clipped;

  // Clipping keeps what lies behind the reference face and its neighbours' planes;
  // a point is a contact only if it is inside the whole hull (a lifter's side face
  // seen from a hull resting on the lifter's top is not).
  bool inside(const Vec3& p) const {
    const Vec3 local = R.transpose() * (p - centre);
    for (int f = 0; f < hull->m_faces.size(); ++f) {
      const btScalar* pl = hull->m_faces[f].m_plane;
      if (pl[0] * local.x() + pl[1] * local.y() + pl[2] * local.z() + pl[3] > 1e-9) return false;
    }
    return true;
  }

  void processTriangle(btVector3* tri, int, int index) override {
    const Vec3 n = Rm * (*normals)[index];
    const Vec3 v0 = Rm * from_bt(tri[0]);
    const double height = (centre - v0).dot(n);
    if (height <= 0 || height >= reach) return;  // behind the wall, or clear of its plane
    // Clear of the plane unless some vertex is below it (the cheap test before clipping).
    double lowest = height;
    for (const Vec3& p : *points) lowest = std::min(lowest, height + (R * p).dot(n));
    if (lowest >= 0) return;
    face.resize(0);
    for (int k = 0; k < 3; ++k) {
      const Vec3 v = Rm * from_bt(tri[k]);
      face.push_back(to_bt(v));
    }
    clip.points.clear();
    clipped.resize(0);
    btPolyhedralContactClipping::clipFaceAgainstHull(btVector3(n.x(), n.y(), n.z()), *hull, body, face, clipped,
                                                     -BT_LARGE_FLOAT, 0, clip);
    double clip_depth = 0;
    std::size_t kept = 0;
    for (auto& pd : clip.points)
      if (pd.second <= reach && inside(pd.first)) {
        clip.points[kept++] = pd;
        clip_depth = std::max(clip_depth, pd.second);
      }
    clip.points.resize(kept);
    // The clip's reference face is the hull face most against n; when the deepest
    // feature is a vertex off that face (a tilted, elongated fragment), the clip
    // misses it. The vertices below the plane over the triangle are then the contact.
    vertex_points.clear();
    double vertex_depth = 0;
    const Vec3 e0 = Rm * from_bt(tri[1]) - v0, e1 = Rm * from_bt(tri[2]) - v0;
    for (const Vec3& p : *points) {
      const Vec3 v = centre + R * p;
      const double d = -(v - v0).dot(n);
      if (d <= 0) continue;
      const Vec3 foot = v + d * n;  // on the triangle's plane
      if (!over_triangle(foot - v0, e0, e1, n)) continue;
      vertex_points.emplace_back(foot, d);
      vertex_depth = std::max(vertex_depth, d);
    }
    if (vertex_depth > clip_depth * (1 + 1e-6) + 1e-12) {
      for (const auto& [p, depth] : vertex_points) out->push_back(RawContact{a, b, p, n, depth});
      return;
    }
    if (clip.points.empty()) return;
    Vec3 c = Vec3::Zero();
    for (const auto& p : clip.points) c += p.first;
    c /= static_cast<double>(clip.points.size());
    double area = 0;  // of the penetrating polygon, a fan about its mean point
    for (std::size_t k = 0; k < clip.points.size(); ++k) {
      const Vec3& p = clip.points[k].first;
      const Vec3& q = clip.points[(k + 1) % clip.points.size()].first;
      area += 0.5 * (p - c).cross(q - c).norm();
    }
    if (!(area > 0)) area = 1e-12;
    for (const auto& [p, depth] : clip.points) {
      RawContact r{a, b, p, n, depth};
      r.weight = depth * area / static_cast<double>(clip.points.size());
      out->push_back(r);
    }
  }

  // Whether u (in the triangle's plane, from its first corner) lies over the triangle
  // spanned by e0 and e1 (normal n).
  static bool over_triangle(const Vec3& u, const Vec3& e0, const Vec3& e1, const Vec3& n) {
    const double c0 = e0.cross(u).dot(n), c1 = u.cross(e1).dot(n), c2 = (e1 - e0).cross(u - e0).dot(n);
    return (c0 >= 0 && c1 >= 0 && c2 >= 0) || (c0 <= 0 && c1 <= 0 && c2 <= 0);
  }
  std::vector<std::pair<Vec3, double>> vertex_points;
};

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
    // Hull pairs: GJK finds the separating normal, then Bullet clips the two hulls'
    // faces (m_enableSatConvex left off: its 900 edge-edge axes per pair of 20-face
    // hulls cost 20 times GJK, measured on scenes/lab-3d-fragments.toml).

    for (int i = 0; i < m.body_count(); ++i) {
      const BodyModel& b = m.bodies[i];
      std::unique_ptr<btConvexShape> shape;
      // The charge's bodies are alike: they share one shape (a hull's polyhedral
      // features cost a convex-hull computation each).
      if (i > 0 && b.same_geometry(m.bodies[i - 1])) {
        body_shapes_.push_back(body_shapes_.back());
      } else if (b.shape == Shape::Sphere) {
        shape = std::make_unique<btSphereShape>(b.radius);
      } else if (b.shape == Shape::Hull) {
        auto hull = std::make_unique<btConvexHullShape>();
        for (const Vec3& p : *b.hull) hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
        hull->recalcLocalAabb();
        // Faces and edges for Bullet's polyhedral clipping (GJK's normal, then the two
        // hulls' faces clipped): a face resting on a face gets its corners, where
        // GJK/EPA's perturbed points wander over it.
        hull->initializePolyhedralFeatures();
        // Bullet grows a hull by its margin (0.04 m by default, most of a lab ball):
        // keep it a small fraction of the body so that the contact is the mesh's surface.
        hull->setMargin(btScalar(kHullMargin * b.radius));
        shape = std::move(hull);
      } else {
        shape = std::make_unique<btCylinderShape>(btVector3(b.radius, 0.5 * b.length, b.radius));
        shape->setMargin(btScalar(0.04 * b.radius));
      }
      if (shape) {
        body_shapes_.push_back(shape.get());
        shapes_.push_back(std::move(shape));
      }
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(body_shapes_.back());
      obj->setUserIndex(i);
      // A hull meets the mesh through HullAgainstMesh, not Bullet's pair.
      const bool hull = b.shape == Shape::Hull;
      world_->addCollisionObject(obj.get(), kBodies, hull ? kBodies : kBodies | kMesh);
      if (hull) hulls_.push_back(i);
      objects_.push_back(std::move(obj));
    }
    for (std::size_t p = 0; p < m.parts.size(); ++p) {
      meshes_.push_back(std::make_unique<MeshBvh>(m.parts[p].mesh));
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(meshes_.back()->shape());
      obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT | btCollisionObject::CF_KINEMATIC_OBJECT);
      obj->setUserIndex(-1 - static_cast<int>(p));
      world_->addCollisionObject(obj.get(), kMesh, kBodies);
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
    for (const int i : hulls_) hull_against_mesh(m, s, i, Rm, out);
  }

 private:
  static constexpr int kBodies = 1, kMesh = 2;  // broadphase groups

  void hull_against_mesh(const MillModel& m, const MillState& s, int i, const Mat3& Rm, std::vector<RawContact>& out) {
    const auto* shape = static_cast<const btConvexHullShape*>(body_shapes_[i]);
    HullAgainstMesh q;
    q.hull = shape->getConvexPolyhedron();
    q.body = objects_[i]->getWorldTransform();
    q.Rm = Rm;
    q.centre = s.x[i];
    q.points = m.bodies[i].hull.get();
    q.R = s.q[i].toRotationMatrix() * m.bodies[i].R_bp.transpose();
    q.reach = m.bodies[i].radius;
    q.a = i;
    q.out = &out;
    // The hull's box in the mill frame, where the BVH lives.
    btTransform in_mill = to_bt(Vec3::Zero(), Rm.transpose()) * q.body;
    btVector3 lo, hi;
    shape->getAabb(in_mill, lo, hi);
    for (std::size_t p = 0; p < meshes_.size(); ++p) {
      q.b = -1 - static_cast<int>(p);
      q.normals = &meshes_[p]->normals();
      meshes_[p]->shape()->processAllTriangles(&q, lo, hi);
    }
  }

  std::vector<int> hulls_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::vector<std::unique_ptr<btConvexShape>> shapes_;  // one per distinct body
  std::vector<btConvexShape*> body_shapes_;              // per body, into shapes_
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<std::unique_ptr<MeshBvh>> meshes_;
  std::vector<std::unique_ptr<btCollisionObject>> mesh_objects_;
};

}  // namespace

std::unique_ptr<CollisionDetector> make_bullet_detector(const MillModel& m) {
  return std::make_unique<BulletDetector>(m);
}

}  // namespace millsim
