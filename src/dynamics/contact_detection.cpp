// Stage 1: touching points from the backend, merged to one contact per touching
// pair (collision/merge.hpp), in a deterministic order.
#include "collision/merge.hpp"
#include "dynamics/stages.hpp"

namespace millsim {

void detect_contacts(const MillModel& m, MillState& s, Workspace& ws) {
  ws.raw.clear();
  ws.detector->detect(m, s, ws.raw);
  merge_contacts(ws.raw, m.merge_cos, s.contacts);
}

}  // namespace millsim
