// Stage 1: touching points from the backend, merged to one contact per touching
// pair (collision/merge.hpp), in a deterministic order. A threaded backend hands
// its points in blocks that each hold whole pairs: the blocks merge side by side
// and their contacts join in block order, the list one thread would make.
#include "collision/merge.hpp"
#include "core/parallel.hpp"
#include "dynamics/stages.hpp"

namespace millsim {

void detect_contacts(const MillModel& m, MillState& s, Workspace& ws) {
  ws.detector->detect_blocks(m, s, ws.raw_blocks);
  const std::size_t nb = ws.raw_blocks.size();
  if (nb == 1) return merge_contacts(ws.raw_blocks[0], m.merge_cos, s.contacts);
  ws.contact_blocks.resize(nb);
  // The backend's blocks are of bodies (pairs, then the mesh): each merges on the thread
  // that owns its first body, which spreads the work (by block count the pair blocks
  // would all fall to the first thread) and keeps it beside that body's other stages.
  const std::size_t body_blocks = block_count(m.bodies.size(), kBodiesPerBlock);
  const auto body_block = [&](std::size_t k) {
    return ws.raw_blocks[k].empty() ? 0 : static_cast<std::size_t>(ws.raw_blocks[k].front().a) / kBodiesPerBlock;
  };
  for_blocks_by_body(nb, 1, m.threads, body_blocks, body_block, [&](std::size_t k, std::size_t, std::size_t) {
    merge_contacts(ws.raw_blocks[k], m.merge_cos, ws.contact_blocks[k]);
  });
  ws.contact_offsets.assign(nb + 1, 0);
  for (std::size_t k = 0; k < nb; ++k) ws.contact_offsets[k + 1] = ws.contact_offsets[k] + ws.contact_blocks[k].size();
  s.contacts.resize(ws.contact_offsets[nb]);
  for_blocks_by_body(nb, 1, m.threads, body_blocks, body_block, [&](std::size_t k, std::size_t, std::size_t) {
    std::copy(ws.contact_blocks[k].begin(), ws.contact_blocks[k].end(), s.contacts.begin() + ws.contact_offsets[k]);
  });
}

}  // namespace millsim
