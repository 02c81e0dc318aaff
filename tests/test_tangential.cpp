// The two tangential laws on single contacts, against what each defines:
// "history" caps spring + dashpot at mu |f_n| (Coulomb's law as written, LAMMPS
// gran/hooke/history); "spring_cap" tests the spring alone and lets the dashpot
// act uncapped while the contact sticks (LIGGGHTS 3.x tangential_model_history.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact/registry.hpp"

namespace millsim::test {
namespace {

std::unique_ptr<TangentialModel> model(const std::string& name) {
  // Plain dashpots (exact_damping = 0) so c_t = 2 zeta_t sqrt(m_eff kt) exactly.
  auto m = make_model<TangentialModel>(name, [](const std::string& key, double fallback) {
    return key == "exact_damping" ? 0.0 : fallback;
  });
  EXPECT_NE(m, nullptr) << name;
  return m;
}

PairParams params() {
  PairParams p;
  p.kn = 1e4;
  p.kt = 1e4;
  p.zeta_t = 0.4;
  p.mu = 0.3;
  return p;
}

ContactKinematics sliding_along_x(double vt, double dt) {
  ContactKinematics k;
  k.n = Vec3(0, 0, 1);
  k.vt = Vec3(vt, 0, 0);
  k.m_eff = 0.01;
  k.dt = dt;
  return k;
}

TEST(TangentialLaws, FirstStepOfAnImpact) {
  // xi = 0 before the step, v_t = 1 m/s, f_n = 1 N, dt = 1e-5 s: the spring
  // alone (kt v_t dt = 0.1 N) is under the cap (0.3 N), spring + dashpot
  // (0.1 + c_t v_t = 0.1 + 8 N) is not.
  const PairParams p = params();
  const ContactKinematics k = sliding_along_x(1.0, 1e-5);
  const double ct = 2 * 0.4 * std::sqrt(0.01 * 1e4);
  for (const std::string name : {"history", "spring_cap"}) {
    ContactHistory h;
    ContactForces f;
    f.fn = 1.0;
    model(name)->apply(p, k, h, f);
    if (name == "history") {
      EXPECT_NEAR(f.ft.x(), -0.3, 1e-12);  // capped, sliding
      EXPECT_TRUE(f.sliding);
      EXPECT_NEAR(h.xi.x(), 0.3 / 1e4, 1e-15);  // spring truncated to the cap
      // The law stretches the spring to the cap (3e-5 m) past the 1e-5 m the
      // motion gave it: the spring takes more than the force does, and the slip
      // book is negative by the difference (docs/equations.md).
      EXPECT_NEAR(f.p_t + f.d_t, 0.3 * 1.0, 1e-12);  // -f_t . v_t
      EXPECT_NEAR(f.p_t, 1e4 * 3e-5 * 3e-5 / 1e-5, 1e-12);
      EXPECT_NEAR(f.d_t, 1e4 * 3e-5 * (1e-5 - 3e-5) / 1e-5, 1e-12);
    } else {
      EXPECT_NEAR(f.ft.x(), -(1e4 * 1e-5 + ct), 1e-9);  // uncapped: -8.1 N
      EXPECT_FALSE(f.sliding);
      EXPECT_NEAR(h.xi.x(), 1e-5, 1e-18);
      EXPECT_NEAR(f.d_t, ct, 1e-9);             // the dashpot: c_t v_t^2
      EXPECT_NEAR(f.p_t, 1e4 * 1e-5 * 1.0, 1e-12);  // the spring: kt xi . v_t
    }
  }
}

TEST(TangentialLaws, SteadySlidingGivesMuFnInBoth) {
  // A contact sliding at 0.2 m/s for many steps: both hold |f_t| = mu f_n
  // against the slip, with the spring at the cap.
  const PairParams p = params();
  const ContactKinematics k = sliding_along_x(0.2, 1e-4);
  for (const std::string name : {"history", "spring_cap"}) {
    ContactHistory h;
    ContactForces f;
    auto m = model(name);
    for (int i = 0; i < 200; ++i) {
      f = ContactForces{};
      f.fn = 5.0;
      m->apply(p, k, h, f);
    }
    EXPECT_NEAR(f.ft.x(), -1.5, 1e-12) << name;
    EXPECT_NEAR(f.ft.y(), 0.0, 1e-15) << name;
    EXPECT_TRUE(f.sliding) << name;
    EXPECT_NEAR(f.e_t, 0.5 * 1e4 * std::pow(1.5 / 1e4, 2), 1e-15) << name;
  }
}

TEST(TangentialLaws, StickingSpringIsTheSameInBoth) {
  // No slip velocity and a spring under the cap: f_t = -kt xi in both.
  const PairParams p = params();
  const ContactKinematics k = sliding_along_x(0.0, 1e-4);
  for (const std::string name : {"history", "spring_cap"}) {
    ContactHistory h;
    h.xi = Vec3(0, 2e-5, 0);
    ContactForces f;
    f.fn = 5.0;
    model(name)->apply(p, k, h, f);
    EXPECT_NEAR(f.ft.y(), -0.2, 1e-12) << name;
    EXPECT_FALSE(f.sliding) << name;
    EXPECT_NEAR(f.p_t + f.d_t, 0.0, 1e-15) << name;
  }
}

TEST(TangentialLaws, SpringCapProjectsTheSpringOnTheNewPlane) {
  // The contact normal has turned by 30 deg: "history" keeps the spring's
  // length (turns it), "spring_cap" projects it (shortens it by cos 30 deg).
  const PairParams p = params();
  ContactKinematics k = sliding_along_x(0.0, 1e-4);
  const double a = M_PI / 6;
  k.n = Vec3(std::sin(a), 0, std::cos(a));
  for (const std::string name : {"history", "spring_cap"}) {
    ContactHistory h;
    h.xi = Vec3(1e-5, 0, 0);
    ContactForces f;
    f.fn = 5.0;
    model(name)->apply(p, k, h, f);
    EXPECT_NEAR(h.xi.dot(k.n), 0.0, 1e-18) << name;
    EXPECT_NEAR(h.xi.norm(), name == "history" ? 1e-5 : 1e-5 * std::cos(a), 1e-17) << name;
  }
}

// The Coulomb test's shortcut: wherever it says "within" without the root, the root agrees
// (sqrt(mag2) <= cap), down to values one rounding step from the cap; and it says so for all
// but a sliver next to the cap, so the sticking contacts really skip the root.
TEST(TangentialLaws, TheCoulombShortcutNeverContradictsTheRoot) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-12, 6), offset(-1e-12, 1e-12);
  int skipped = 0, checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const double cap = std::pow(10.0, exponent(rng));
    // Right at the boundary: the representable neighbours of cap^2 and of (cap +- ulps)^2.
    double mag = cap;
    for (int u = 0, steps = static_cast<int>(rng() % 5); u < steps; ++u)
      mag = std::nextafter(mag, (rng() & 1) ? 0.0 : 1e300);
    double mag2 = mag * mag;
    if (rng() & 1) mag2 = std::nextafter(mag2, (rng() & 1) ? 0.0 : 1e300);
    if (i % 4 == 0) mag2 = cap * cap * (1 + offset(rng));  // and a little way off
    ++checked;
    if (surely_within(mag2, cap)) {
      ++skipped;
      ASSERT_FALSE(std::sqrt(mag2) > cap) << "cap " << cap << " mag2 " << mag2;
    }
  }
  EXPECT_GT(skipped, checked / 10);
  // Away from the boundary every sticking value skips the root, none that slides does.
  EXPECT_TRUE(surely_within(0.999999999 * 0.999999999, 1.0));
  EXPECT_FALSE(surely_within(1.0, 1.0));
  EXPECT_FALSE(surely_within(1.0000001, 1.0));
  EXPECT_FALSE(surely_within(std::nan(""), 1.0));
  EXPECT_FALSE(surely_within(0.0, 0.0));
}

}  // namespace
}  // namespace millsim::test
