#pragma once
// Dashpot coefficient from a damping ratio, c = 2 zeta' sqrt(m k).
// With exact = true, zeta' = (1 - exp(-2 zeta omega dt)) / (2 omega dt), omega = sqrt(k/m):
// one explicit step then contracts the contact oscillator's phase-space area by
// exactly exp(-2 zeta omega dt), as the continuous law does. Without it the
// explicit step over-damps by a relative zeta omega dt: at dt = t_c/50 and
// zeta = 0.4 the restitution comes out 5 % low (measured, tests/test_normal_impact.cpp).
#include <cmath>

namespace millsim {

inline double dashpot_uncached(double zeta, double m_eff, double k, double dt, bool exact) {
  const double w = std::sqrt(k / m_eff);
  double z = zeta;
  if (exact && zeta > 0 && dt > 0) z = -std::expm1(-2 * zeta * w * dt) / (2 * w * dt);
  return 2 * z * std::sqrt(m_eff * k);
}

// A charge has a handful of (m_eff, k) combinations; the few last ones are kept
// so the expm1 and square roots run once per combination, not once per contact.
inline double dashpot(double zeta, double m_eff, double k, double dt, bool exact) {
  struct Entry { double zeta, m_eff, k, dt, c; bool exact; };
  thread_local Entry cache[4] = {};
  thread_local unsigned next = 0;
  for (const Entry& e : cache)
    if (e.m_eff == m_eff && e.k == k && e.zeta == zeta && e.dt == dt && e.exact == exact && e.m_eff > 0) return e.c;
  const double c = dashpot_uncached(zeta, m_eff, k, dt, exact);
  cache[next++ & 3] = Entry{zeta, m_eff, k, dt, c, exact};
  return c;
}

}  // namespace millsim
