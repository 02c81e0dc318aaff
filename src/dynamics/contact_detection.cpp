// Stage 1: touching points from the backend, merged to one contact per touching
// pair (collision/merge.hpp), in a deterministic order. A threaded backend hands
// its points in blocks that each hold whole pairs: the blocks merge side by side
// and their contacts join in block order, the list one thread would make. A block
// that comes merged (sphere pairs: one point a pair) is taken as it is.
#include "collision/merge.hpp"
#include "core/parallel.hpp"
#include "dynamics/stages.hpp"

namespace millsim {

void detect_contacts(const MillModel& m, MillState& s, Workspace& ws) {
  std::vector<DetectedBlock>& blocks = ws.detected;
  ws.detector->detect_blocks(m, s, blocks);
  const std::size_t nb = blocks.size();
  // A backend that ran on one thread hands at most three blocks (the analytic one: pairs,
  // large bodies' pairs, mesh), too few to share out.
  if (m.threads <= 1 || nb <= 3) {
    // In order: the first block's contacts become the list (the old list's storage goes
    // back to the block for the next step), the others merge onto its end.
    s.contacts.clear();
    for (std::size_t k = 0; k < nb; ++k) {
      DetectedBlock& b = blocks[k];
      if (!b.merged)
        merge_contacts(b.points, m.merge_cos, s.contacts, /*append=*/true);
      else if (s.contacts.empty())
        std::swap(s.contacts, b.contacts);
      else
        s.contacts.insert(s.contacts.end(), b.contacts.begin(), b.contacts.end());
    }
    return;
  }
  ws.contact_blocks.resize(nb);
  // The backend's blocks are of bodies (pairs, then the mesh): each merges on the thread
  // that owns its first body, which spreads the work (by block count the pair blocks
  // would all fall to the first thread) and keeps it beside that body's other stages.
  const std::size_t body_blocks = block_count(m.bodies.size(), kBodiesPerBlock);
  const auto first_body = [&](const DetectedBlock& b) {
    if (b.merged) return b.contacts.empty() ? 0 : b.contacts.front().a;
    return b.points.empty() ? 0 : b.points.front().a;
  };
  const auto body_block = [&](std::size_t k) { return static_cast<std::size_t>(first_body(blocks[k])) / kBodiesPerBlock; };
  const auto merged = [&](std::size_t k) -> const std::vector<Contact>& {
    return blocks[k].merged ? blocks[k].contacts : ws.contact_blocks[k];
  };
  for_blocks_by_body(nb, 1, m.threads, body_blocks, body_block, [&](std::size_t k, std::size_t, std::size_t) {
    if (!blocks[k].merged) merge_contacts(blocks[k].points, m.merge_cos, ws.contact_blocks[k]);
  });
  ws.contact_offsets.assign(nb + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) ws.contact_offsets[k + 1] = ws.contact_offsets[k] + merged(k).size();
  s.contacts.resize(ws.contact_offsets[nb]);
  for_blocks_by_body(nb, 1, m.threads, body_blocks, body_block, [&](std::size_t k, std::size_t, std::size_t) {
    std::copy(merged(k).begin(), merged(k).end(), s.contacts.begin() + ws.contact_offsets[k]);
  });
}

}  // namespace millsim
