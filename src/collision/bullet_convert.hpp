#pragma once
// Between Eigen's types (the project's) and Bullet's, for the code that talks to
// Bullet: the detectors and the dynamics world.
#include <LinearMath/btTransform.h>

#include "core/types.hpp"

namespace millsim {

inline btVector3 to_bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
inline btQuaternion to_bt(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
inline btMatrix3x3 to_bt(const Mat3& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}
inline btTransform to_bt(const Vec3& x, const Mat3& R) { return btTransform(to_bt(R), to_bt(x)); }
inline Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
inline Quat from_bt(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }

}  // namespace millsim
