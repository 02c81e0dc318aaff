#include "collision/merge.hpp"

#include <algorithm>

namespace millsim {

void merge_contacts(std::vector<RawContact>& raw, double merge_cos, std::vector<Contact>& out, bool append) {
  if (!append) out.clear();
  std::vector<char> used;
  for (std::size_t i = 0; i < raw.size();) {
    std::size_t j = i;
    while (j < raw.size() && raw[j].a == raw[i].a && raw[j].b == raw[i].b) ++j;
    if (j - i == 1) {  // the common case: nothing to merge
      const RawContact& r = raw[i];
      out.push_back(Contact{r.a, r.b, r.point, r.normal, r.depth});
      i = j;
      continue;
    }
    const bool mesh = raw[i].b < 0;
    used.assign(j - i, 0);
    for (;;) {
      std::size_t seed = j;
      for (std::size_t k = i; k < j; ++k)
        if (!used[k - i] && (seed == j || raw[k].depth > raw[seed].depth)) seed = k;
      if (seed == j) break;
      double wsum = 0, dmax = 0;
      Vec3 p = Vec3::Zero(), n = Vec3::Zero();
      for (std::size_t k = i; k < j; ++k) {
        if (used[k - i]) continue;
        if (mesh && raw[k].normal.dot(raw[seed].normal) < merge_cos) continue;
        used[k - i] = 1;
        const double w = raw[k].weight > 0 ? raw[k].weight : raw[k].depth;
        wsum += w;
        p += w * raw[k].point;
        n += w * raw[k].normal;
        dmax = std::max(dmax, raw[k].depth);
      }
      out.push_back(Contact{raw[i].a, raw[i].b, p / wsum, n.normalized(), dmax});
    }
    i = j;
  }
}

}  // namespace millsim
