// Part of stage 2: which contact of this step continues which contact of the
// last one, so its springs carry over. One entry goes to at most one contact:
// a body pair has one contact, so its entry is the one with the same partner;
// the contacts of a body with one mesh part take entries best first (the
// closest normals), each entry once. Without the "once", a contact that appears
// next to a loaded one (a ball settling into a crease) copies its spring and the
// tangential force doubles. The window is the merge angle: two contacts of one
// part are at least that far apart, so a contact whose normal turned further
// than that between steps is another one.
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "dynamics/stages.hpp"

namespace millsim {

double history_window_cos(const MillModel& m) {
  // merge_cos = cos(merge angle); at least 1 deg, which no persistent contact turns through in a step.
  return std::min(m.merge_cos, std::cos(M_PI / 180));
}

// Mesh contacts only: body pairs are matched where their forces are computed
// (take_pair_history), so the pass over the many pair contacts reads each
// body's history once. A body's mesh contacts sit together in the contact list
// (the backends report them body by body) and take only that body's entries, so
// each run of them is matched on its own, runs side by side on threads: the
// greedy order within a run is the one a sort of all candidates would give it.
void match_history(const MillModel& m, MillState& s, Workspace& ws) {
  const double window = history_window_cos(m);
  const std::size_t nc = s.contacts.size();
  ws.match.assign(nc, -1);
  // Runs of mesh contacts of one body, [first, end): listed by the block of contacts
  // each starts in, joined in block order (the list one scan would make).
  const auto mesh = [&](std::size_t ci) { return s.contacts[ci].b < 0; };
  const auto starts_run = [&](std::size_t ci) {
    return mesh(ci) && (ci == 0 || !mesh(ci - 1) || s.contacts[ci - 1].a != s.contacts[ci].a);
  };
  ws.run_blocks.resize(block_count(nc, kContactsPerBlock));
  for_blocks(nc, kContactsPerBlock, m.threads, [&](std::size_t k, std::size_t c0, std::size_t c1) {
    auto& runs = ws.run_blocks[k];
    runs.clear();
    for (std::size_t ci = c0; ci < c1; ++ci) {
      if (!starts_run(ci)) continue;
      std::size_t cj = ci + 1;
      while (cj < nc && mesh(cj) && s.contacts[cj].a == s.contacts[ci].a) ++cj;
      runs.push_back({ci, cj});
    }
  });
  ws.mesh_runs.clear();
  for (const auto& runs : ws.run_blocks) ws.mesh_runs.insert(ws.mesh_runs.end(), runs.begin(), runs.end());
  constexpr std::size_t kRunsPerBlock = 64;
  const std::size_t blocks = block_count(ws.mesh_runs.size(), kRunsPerBlock);
  ws.candidate_blocks.resize(blocks);
  for_blocks(ws.mesh_runs.size(), kRunsPerBlock, m.threads, [&](std::size_t k, std::size_t r0, std::size_t r1) {
    std::vector<Workspace::Candidate>& cands = ws.candidate_blocks[k];
    for (std::size_t r = r0; r < r1; ++r) {
      const auto [c0, c1] = ws.mesh_runs[r];
      const int a = s.contacts[c0].a;
      const int e0 = s.history.start[a], e1 = s.history.start[a + 1];
      char* const taken = s.history.taken.data();
      cands.clear();
      for (std::size_t ci = c0; ci < c1; ++ci) {
        const Contact& c = s.contacts[ci];
        for (int ei = e0; ei < e1; ++ei) {
          if (s.history.partner[ei] != c.b) continue;
          const double d = s.history.normal(ei).dot(c.normal);
          if (d >= window) cands.push_back({d, static_cast<int>(ci), ei});
        }
      }
      if (cands.empty()) continue;
      // Best first; ties go to the earlier contact and entry, so the result depends only on the state.
      std::sort(cands.begin(), cands.end(), [](const auto& x, const auto& y) {
        if (x.dot != y.dot) return x.dot > y.dot;
        return x.contact != y.contact ? x.contact < y.contact : x.entry < y.entry;
      });
      for (const auto& cand : cands) {
        if (ws.match[cand.contact] >= 0) continue;
        if (taken[cand.entry]) continue;
        taken[cand.entry] = 1;
        ws.match[cand.contact] = cand.entry;
      }
    }
  });
}

}  // namespace millsim
