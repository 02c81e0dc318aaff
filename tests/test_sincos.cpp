// The balls' packed update takes the sine and the cosine of one argument from one call
// of sincos (bullet_world.cpp, update_balls), where Bullet calls sin and cos. That gives
// Bullet's bits only because glibc's sincos runs the very routines sin and cos run; this
// holds it to that on the arguments a tick makes (half an angle times dt: 1e-12 to a few
// radians) and on the edges (signed zeros, subnormals, multiples of pi), so that a libm
// where it does not hold fails here and not as a drift in a run.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace {

bool same(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }

int differing(double x) {
  // volatile: the compiler may not fold or fuse the calls it is given
  volatile double arg = x;
  const double s = std::sin(arg), c = std::cos(arg);
  double s2, c2;
  sincos(arg, &s2, &c2);
  return same(s, s2) && same(c, c2) ? 0 : 1;
}

TEST(Libm, SincosGivesTheBitsOfSinAndCos) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> decade(-12, 1), unit(0, 1);
  int bad = 0;
  for (int i = 0; i < 400000; ++i) {
    const double x = std::pow(10.0, decade(g)) * (unit(g) < 0.5 ? -1 : 1);
    bad += differing(x);
  }
  for (double x : {0.0, -0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(), 1e-300,
                   M_PI / 4, M_PI / 2, M_PI, 2 * M_PI, 0.5 * 2.153 * 1.015e-4, 1e5, 1e22})
    bad += differing(x) + differing(-x);
  EXPECT_EQ(bad, 0);
}

}  // namespace
