#pragma once
// Closest points of two segments p1 + s d1 and p2 + t d2, s, t in [0, 1]
// (Ericson, Real-Time Collision Detection, 5.1.9).
#include <algorithm>

#include "core/types.hpp"

namespace millsim {

struct SegmentPair {
  double s, t;
  Vec3 c1, c2;
};

inline SegmentPair closest_segments(const Vec3& p1, const Vec3& d1, const Vec3& p2, const Vec3& d2) {
  const Vec3 r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) {
  } else if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.5;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return SegmentPair{s, t, p1 + s * d1, p2 + t * d2};
}

}  // namespace millsim
