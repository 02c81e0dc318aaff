#include "dynamics/rigid_rotation.hpp"

#include <cmath>

namespace millsim {
namespace {

// Flow of H_k = pi_k^2 / (2 I_k): pi turns by -theta about axis k, the attitude by +theta.
void axis_flow(int k, const Vec3& inertia, double h, Vec3& pi, Quat& q) {
  const double theta = h * pi[k] / inertia[k];
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double c = std::cos(theta), s = std::sin(theta);
  const double pi_i = pi[i], pi_j = pi[j];
  pi[i] = c * pi_i + s * pi_j;
  pi[j] = -s * pi_i + c * pi_j;
  q = q * Quat(Eigen::AngleAxisd(theta, Vec3::Unit(k)));
}

}  // namespace

void free_rotation(const Vec3& inertia, double h, Vec3& pi, Quat& q) {
  const double imax = inertia.maxCoeff(), imin = inertia.minCoeff();
  if (imax - imin <= 1e-12 * imax) {
    const Vec3 w = pi / inertia[0];
    const double angle = w.norm() * h;
    if (angle > 0) q = q * Quat(Eigen::AngleAxisd(angle, w.normalized()));
  } else {
    axis_flow(0, inertia, 0.5 * h, pi, q);
    axis_flow(1, inertia, 0.5 * h, pi, q);
    axis_flow(2, inertia, h, pi, q);
    axis_flow(1, inertia, 0.5 * h, pi, q);
    axis_flow(0, inertia, 0.5 * h, pi, q);
  }
  q.normalize();
}

}  // namespace millsim
