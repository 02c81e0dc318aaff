// Claim 5: a charge at rest in the stopped mill settles and stays still (no
// creep over 5 s), and the contact forces on the mill add up to its weight.
#include <gtest/gtest.h>

#include "fixtures.hpp"

namespace millsim::test {
namespace {

TEST(StaticCharge, SettlesStaysStillAndTheShellCarriesItsWeight) {
  // The lab's soft kn = 1e4 N/m: overlaps of a few tenths of a millimetre here.
  MillModel m = mill_model(0.15, 150, 0.0, pair(1e4, 0.4, 0.35), 0.0, 3.0);
  MillState s = initial_state(m);
  Workspace ws(m);
  ws.keep_loads = true;  // reads the mill's push contact by contact
  while (s.time < 0) step(m, s, ws);  // settle 3 s
  const std::vector<Vec3> x0 = s.x;
  double weight = 0;
  for (const auto& b : m.bodies) weight += b.mass * 9.81;
  double fy_sum = 0, ke_max = 0;
  int samples = 0;
  while (s.time < 5.0) {
    step(m, s, ws);
    Vec3 f = Vec3::Zero();
    for (std::size_t k = 0; k < s.contacts.size(); ++k)
      if (s.contacts[k].b < 0) f += ws.load[k].force;  // the mill's push on the balls
    fy_sum += f.y();
    ++samples;
    double ke = 0;
    for (std::size_t i = 0; i < s.v.size(); ++i) ke += 0.5 * m.bodies[i].mass * s.v[i].squaredNorm();
    ke_max = std::max(ke_max, ke);
  }
  double creep = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) creep = std::max(creep, (s.x[i] - x0[i]).norm());
  EXPECT_LT(creep, 1e-4) << "largest displacement over 5 s [m]";
  EXPECT_LT(ke_max, 1e-6) << "kinetic energy while at rest [J]";
  EXPECT_NEAR(fy_sum / samples, weight, 0.005 * weight);
}

}  // namespace
}  // namespace millsim::test
