#pragma once
// What the run loop watches at every output sample, so that a run whose bodies
// leave the mill (a mesh in mm read as m, a hole in the shell, tunnelling at an
// absurd speed or gravity) or whose books stop balancing ends with an error
// instead of a complete file that looks right.
#include <string>

#include "model/model.hpp"
#include "model/state.hpp"

namespace millsim {

struct Health {
  int escaped = 0;            // bodies outside the mill's hull now
  double worst_overlap = 0;   // largest contact overlap over the smaller radius involved
  int worst_a = -1, worst_b = 0;  // its contact's bodies (b < 0: mill part -1 - b)
  double balance = 0;         // |balance error| over the ledger's scale
};

// Limits past which a run fails (docs/reliability.md).
constexpr int kMaxEscaped = 0;
constexpr double kMaxOverlap = 0.75;  // of the radius; lab runs reach 0.2-0.3 with their soft kn = 1e4 N/m
constexpr double kMaxBalance = 1e-6;  // relative; the ledger closes to ~1e-14

Health check_health(const MillModel& m, const MillState& s);
// "" while healthy, otherwise one line saying what went wrong, where and when.
std::string health_failure(const MillModel& m, const MillState& s, const Health& h);

}  // namespace millsim
