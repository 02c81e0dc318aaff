#pragma once
// Collision detection behind one interface: the rest of the code sees RawContacts
// and never a Bullet type. Two backends: Bullet's full pipeline (GJK/EPA, any
// convex shape), and the analytic one for spheres and cylinders (cell list for
// body pairs, Bullet's BVH of the mill mesh, closed-form narrowphase).
#include <cstdint>
#include <memory>
#include <vector>

#include "collision/raw_contact.hpp"
#include "model/model.hpp"
#include "model/state.hpp"

namespace millsim {

// One block of detection's output: points for the merge, or (merged) its contacts.
struct DetectedBlock {
  std::vector<RawContact> points;
  std::vector<Contact> contacts;
  bool merged = false;
};

class CollisionDetector {
 public:
  virtual ~CollisionDetector() = default;
  // Appends the touching points at the state's positions and mill angle, in an
  // order that depends only on the state (determinism), the points of one pair
  // next to each other.
  virtual void detect(const MillModel& m, const MillState& s, std::vector<RawContact>& out) = 0;
  // The same points cut into blocks, in order (joined, they are detect()'s list), a
  // pair's points never split between two blocks: each block merges on its own, on
  // its own thread. One block unless the backend runs threads. A block whose pairs
  // each touch at one point (sphere pairs) may come as its contacts instead: the
  // merge of one point is a copy, and skipping it saves a write and a read of every
  // point (docs/performance.md, -O3 and fewer copies).
  virtual void detect_blocks(const MillModel& m, const MillState& s, std::vector<DetectedBlock>& blocks) {
    blocks.resize(1);
    blocks[0].points.clear();
    blocks[0].merged = false;
    detect(m, s, blocks[0].points);
  }
  // How many times the backend rebuilt its neighbour list (0: it keeps none).
  virtual std::uint64_t list_builds() const { return 0; }
};

std::unique_ptr<CollisionDetector> make_bullet_detector(const MillModel& m);
std::unique_ptr<CollisionDetector> make_analytic_detector(const MillModel& m);
std::unique_ptr<CollisionDetector> make_detector(const MillModel& m);

}  // namespace millsim
