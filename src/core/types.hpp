#pragma once
// Eigen aliases used across the core. Everything is double precision, SI units.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace millsim {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
}  // namespace millsim
