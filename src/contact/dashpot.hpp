#pragma once
// Dashpot coefficient from a damping ratio, c = 2 zeta' sqrt(m k).
// With exact = true, zeta' = (1 - exp(-2 zeta omega dt)) / (2 omega dt), omega = sqrt(k/m):
// one explicit step then contracts the contact oscillator's phase-space area by
// exactly exp(-2 zeta omega dt), as the continuous law does. Without it the
// explicit step over-damps by a relative zeta omega dt: at dt = t_c/50 and
// zeta = 0.4 the restitution comes out 5 % low (measured, tests/test_normal_impact.cpp).
#include <cmath>

namespace millsim {

inline double dashpot(double zeta, double m_eff, double k, double dt, bool exact) {
  const double w = std::sqrt(k / m_eff);
  double z = zeta;
  if (exact && zeta > 0 && dt > 0) z = -std::expm1(-2 * zeta * w * dt) / (2 * w * dt);
  return 2 * z * std::sqrt(m_eff * k);
}

}  // namespace millsim
