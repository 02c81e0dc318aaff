#pragma once
// Runs compared byte for byte (threads, the fused law, the balls' lanes): a model stepped
// a given number of times, and the state's arrays compared as memory.
#include <cstring>
#include <vector>

#include "dynamics/initial_state.hpp"
#include "dynamics/step.hpp"
#include "dynamics/workspace.hpp"

namespace millsim::test {

template <class V>
bool same_bytes(const std::vector<V>& x, const std::vector<V>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(V)) == 0;
}

struct Stepped {
  MillState s;
  double torque_sum = 0;  // the motor torque summed over the steps
};

inline Stepped run_steps(const MillModel& m, int steps) {
  Stepped r{initial_state(m)};
  Workspace ws(m);
  for (int k = 0; k < steps; ++k) {
    step(m, r.s, ws);
    r.torque_sum += r.s.mill_torque;
  }
  return r;
}

}  // namespace millsim::test
