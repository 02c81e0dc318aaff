// Claims 2-4: friction and torque models against closed forms.
//  - a sphere launched sliding reaches pure rolling at 5/7 v0 after 2 v0/(7 mu g),
//    and friction has dissipated 2/7 of the launch energy;
//  - on an incline it rolls with a = 5/7 g sin(theta) when tan(theta) < 3.5 mu,
//    and slides with a = g (sin(theta) - mu cos(theta)) otherwise -- on a floor of
//    many small triangles, so the static spring must survive triangle crossings;
//  - with the scaled torque at alpha = 0 a sliding sphere never spins;
//  - constant-torque and epsd rolling resistance decelerate a rolling sphere at
//    5/7 mu_r g.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/registry.hpp"
#include "dynamics/energy.hpp"
#include "fixtures.hpp"

namespace millsim::test {
namespace {

constexpr double kR = 0.025, kM = 0.0438, kG = 9.81;

struct Floor {
  MillModel m;
  MillState s;
};

Floor on_floor(double mu, Vec3 gravity, int cells, ContactLawNames law = {}, double mu_r = 0, double alpha = 1) {
  ModelSpec spec;
  spec.bodies = {sphere(kR, kM)};
  spec.parts = {floor_mesh(2.0, cells)};
  spec.pair = pair(1e6, 0.3, mu);  // stiff: overlap 0.4 um, the lever arm stays R
  spec.pair.mu_r = mu_r;
  spec.pair.zeta_r = 0.3;
  spec.gravity = gravity;
  spec.law = law;
  spec.alpha = alpha;
  Floor f{make_model(spec), {}};
  const double g_n = -gravity.y();
  f.s = state_at(f.m, {Vec3(-1.5, kR - kM * g_n / 1e6, 0.3)});
  f.s.time = 0;
  return f;
}

double slip(const MillState& s) { return (s.v[0] + s.w[0].cross(Vec3(0, -kR, 0))).norm(); }

TEST(Friction, SlidingSphereReachesRollingAtFiveSeventhsOfItsSpeed) {
  for (int cells : {1, 40}) {
    const double v0 = 2.0, mu = 0.3;
    Floor f = on_floor(mu, Vec3(0, -kG, 0), cells);
    f.s.v[0] = Vec3(v0, 0, 0);
    Workspace ws(f.m);
    const double e0 = kinetic_translational(f.m, f.s);
    double t_roll = -1;
    for (int k = 0; k < 200000 && f.s.time < 0.5; ++k) {
      step(f.m, f.s, ws);
      if (t_roll < 0 && slip(f.s) < 1e-3 * v0) t_roll = f.s.time;
    }
    const double t_expected = 2 * v0 / (7 * mu * kG);
    EXPECT_NEAR(t_roll, t_expected, 0.02 * t_expected) << cells << " cells";
    EXPECT_NEAR(f.s.v[0].x(), 5.0 / 7.0 * v0, 0.02 * 5.0 / 7.0 * v0) << cells << " cells";
    EXPECT_NEAR(f.s.energy.diss_t, 2.0 / 7.0 * e0, 0.02 * 2.0 / 7.0 * e0) << cells << " cells";
  }
}

TEST(Friction, InclineRollsOrSlidesAtTheAnalyticAcceleration) {
  const double mu = 0.3;  // rolling below tan(theta) = 1.05, i.e. 46.4 deg
  for (double deg : {10.0, 30.0, 40.0, 55.0, 70.0}) {
    const double th = deg * M_PI / 180;
    // The floor stays y = 0; gravity is tilted so the slope runs along +x.
    Floor f = on_floor(mu, Vec3(kG * std::sin(th), -kG * std::cos(th), 0), 60);
    Workspace ws(f.m);
    const double x0 = f.s.x[0].x(), T = 0.8;
    while (f.s.time < T) step(f.m, f.s, ws);
    const double a = 2 * (f.s.x[0].x() - x0) / (f.s.time * f.s.time);
    const double expected = std::tan(th) < 3.5 * mu ? 5.0 / 7.0 * kG * std::sin(th)
                                                    : kG * (std::sin(th) - mu * std::cos(th));
    EXPECT_NEAR(a, expected, 0.02 * expected) << deg << " deg";
  }
}

TEST(TorqueModels, ScaledTorqueAtAlphaZeroNeverSpinsASlidingSphere) {
  ContactLawNames law;
  law.torque = "scaled";
  const double v0 = 2.0, mu = 0.3;
  Floor f = on_floor(mu, Vec3(0, -kG, 0), 1, law, 0, 0.0);
  f.s.v[0] = Vec3(v0, 0, 0);
  Workspace ws(f.m);
  double wmax = 0;
  while (f.s.time < 0.4) {
    step(f.m, f.s, ws);
    wmax = std::max(wmax, f.s.w[0].norm());
    EXPECT_GT(f.s.v[0].x(), 0.0);  // still sliding forward
  }
  EXPECT_LT(wmax, 1e-12);  // rounding only: the normal force points through the centre
  // Pure sliding: v = v0 - mu g t.
  EXPECT_NEAR(f.s.v[0].x(), v0 - mu * kG * f.s.time, 0.02 * v0);
}

class RollingResistance : public ::testing::TestWithParam<std::string> {};

TEST_P(RollingResistance, DeceleratesARollingSphereAtFiveSeventhsMuRG) {
  ContactLawNames law;
  law.rolling = GetParam();
  const double v0 = 1.0, mu_r = 0.05;
  Floor f = on_floor(0.5, Vec3(0, -kG, 0), 1, law, mu_r);
  f.s.v[0] = Vec3(v0, 0, 0);
  f.s.w[0] = Vec3(0, 0, -v0 / kR);  // rolling without slip
  Workspace ws(f.m);
  // Fit v(t) over a window once the rolling spring (epsd) is fully mobilised.
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  while (f.s.time < 2.0) {
    step(f.m, f.s, ws);
    if (f.s.time > 0.2 && f.s.time < 1.8) {
      st += f.s.time;
      sv += f.s.v[0].x();
      stt += f.s.time * f.s.time;
      stv += f.s.time * f.s.v[0].x();
      ++n;
    }
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  const double expected = -5.0 / 7.0 * mu_r * kG;
  EXPECT_NEAR(slope, expected, 0.02 * std::abs(expected));
  EXPECT_GT(f.s.energy.diss_r, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Models, RollingResistance, ::testing::Values("constant", "epsd", "cdt"));

}  // namespace
}  // namespace millsim::test

namespace millsim::test {
namespace {

// The rolling laws on one contact against their definitions: "constant" brakes
// the rotation relative to the other surface with mu_r R_eff |f_n|; "cdt"
// (LIGGGHTS) uses mu_r kn delta R_eff, omega_a alone against a wall, and
// R_a - delta/2 as the wall's lever.
TEST(RollingLaws, CdtAgainstAWallBrakesTheAbsoluteSpin) {
  PairParams p;
  p.kn = 1e4;
  p.mu_r = 0.02;
  ContactKinematics k;
  k.n = Vec3(0, 1, 0);
  k.delta = 1e-4;
  k.r_eff = 0.025;
  k.wall = true;
  k.w_b = Vec3(0, 0, 2.0);   // the mill turning
  k.w_rel = Vec3(0, 0, 0);   // the ball carried round with it
  const ParamFn param = [](const std::string&, double fallback) { return fallback; };
  const auto constant = millsim::make_model<RollingModel>("constant", param);
  const auto cdt = millsim::make_model<RollingModel>("cdt", param);
  ASSERT_TRUE(constant && cdt);
  ContactHistory h;
  ContactForces fc, fd;
  fc.fn = fd.fn = p.kn * k.delta + 0.3;  // a dashpot part on top of the spring
  constant->apply(p, k, h, fc);
  cdt->apply(p, k, h, fd);
  EXPECT_EQ(fc.m_roll.norm(), 0.0);  // no relative rolling, no torque
  EXPECT_NEAR(fd.m_roll.z(), -0.02 * 1e4 * 1e-4 * (0.025 - 0.5e-4), 1e-15);
  // A pair rolling and twisting: cdt's torque is smaller by |w_t| / |w|.
  k.wall = false;
  k.w_b = Vec3::Zero();
  k.w_rel = Vec3(3, 4, 0);  // 3 rad/s rolling, 4 rad/s twisting about n
  fc = fd = ContactForces{};
  fc.fn = fd.fn = p.kn * k.delta;
  constant->apply(p, k, h, fc);
  cdt->apply(p, k, h, fd);
  EXPECT_NEAR(fc.m_roll.x(), -0.02 * 0.025 * 1.0, 1e-15);
  EXPECT_NEAR(fd.m_roll.x(), -0.02 * 0.025 * 1.0 * 3.0 / 5.0, 1e-15);
  EXPECT_NEAR(fd.m_roll.y(), 0.0, 1e-15);
}

}  // namespace
}  // namespace millsim::test
