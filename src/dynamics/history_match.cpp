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

#include "dynamics/stages.hpp"

namespace millsim {

double history_window_cos(const MillModel& m) {
  // merge_cos = cos(merge angle); at least 1 deg, which no persistent contact turns through in a step.
  return std::min(m.merge_cos, std::cos(M_PI / 180));
}

int take_pair_history(std::vector<HistoryEntry>& prev, int b) {
  for (std::size_t ei = 0; ei < prev.size(); ++ei) {
    HistoryEntry& e = prev[ei];
    if (e.b != b) continue;
    if (e.taken) return -1;
    e.taken = true;
    return static_cast<int>(ei);
  }
  return -1;
}

// Mesh contacts only: body pairs are matched where their forces are computed
// (take_pair_history), so the pass over the many pair contacts reads each
// body's history once.
void match_history(const MillModel& m, MillState& s, Workspace& ws) {
  const double window = history_window_cos(m);
  ws.match.assign(s.contacts.size(), -1);
  ws.candidates.clear();
  for (std::size_t ci = 0; ci < s.contacts.size(); ++ci) {
    const Contact& c = s.contacts[ci];
    if (c.b >= 0) continue;
    std::vector<HistoryEntry>& prev = s.history[c.a];
    for (std::size_t ei = 0; ei < prev.size(); ++ei) {
      const HistoryEntry& e = prev[ei];
      if (e.b != c.b) continue;
      const double d = e.normal.dot(c.normal);
      if (d >= window) ws.candidates.push_back({d, static_cast<int>(ci), static_cast<int>(ei)});
    }
  }
  if (ws.candidates.empty()) return;
  // Best first; ties go to the earlier contact and entry, so the result depends only on the state.
  std::sort(ws.candidates.begin(), ws.candidates.end(), [](const auto& x, const auto& y) {
    if (x.dot != y.dot) return x.dot > y.dot;
    return x.contact != y.contact ? x.contact < y.contact : x.entry < y.entry;
  });
  for (const auto& cand : ws.candidates) {
    if (ws.match[cand.contact] >= 0) continue;
    HistoryEntry& e = s.history[s.contacts[cand.contact].a][cand.entry];
    if (e.taken) continue;
    e.taken = true;
    ws.match[cand.contact] = cand.entry;
  }
}

}  // namespace millsim
