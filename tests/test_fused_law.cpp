// The fused default law (contact/fused_linear_history.cpp) against its four sub-models
// applied contact by contact: the same bits in every field, on random contacts that
// stick, slide, sit at the Coulomb cap to the last bits, start without a spring, turn
// their spring through 90 degrees, pull (no_tension) or have no tangential spring; and
// the same bytes for a whole lab-3d and lab-2d run with the fused kernel and without.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <random>

#include "contact/contact_law.hpp"
#include "dynamics/initial_state.hpp"
#include "dynamics/step.hpp"
#include "dynamics/workspace.hpp"
#include "scene/load_scene.hpp"
#include "same_run.hpp"

namespace millsim::test {
namespace {

ParamFn params(double no_tension, double exact) {
  return [=](const std::string& key, double fallback) {
    if (key == "no_tension") return no_tension;
    if (key == "exact_damping") return exact;
    return fallback;
  };
}

bool same(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }
bool same(const Vec3& x, const Vec3& y) { return same(x.x(), y.x()) && same(x.y(), y.y()) && same(x.z(), y.z()); }

// Every field of the two outcomes, bit for bit; the first field that differs, or "".
std::string first_difference(const ContactForces& a, const ContactForces& b, const ContactHistory& ha,
                             const ContactHistory& hb) {
  if (!same(a.fn, b.fn)) return "fn";
  if (!same(a.ft, b.ft)) return "ft";
  if (!same(a.ma_t, b.ma_t)) return "ma_t";
  if (!same(a.mb_t, b.mb_t)) return "mb_t";
  if (!same(a.m_roll, b.m_roll)) return "m_roll";
  if (!same(a.e_n, b.e_n) || !same(a.e_t, b.e_t) || !same(a.e_r, b.e_r)) return "e_*";
  if (!same(a.p_n, b.p_n) || !same(a.p_t, b.p_t) || !same(a.p_r, b.p_r)) return "p_*";
  if (!same(a.d_n, b.d_n)) return "d_n";
  if (!same(a.d_t, b.d_t)) return "d_t";
  if (!same(a.d_r, b.d_r)) return "d_r";
  if (!same(a.lost_t, b.lost_t) || !same(a.lost_r, b.lost_r)) return "lost_*";
  if (a.sliding != b.sliding) return "sliding";
  if (!same(ha.xi, hb.xi)) return "xi";
  if (!same(ha.mr, hb.mr)) return "mr";
  return "";
}

struct Case {
  PairParams p;
  ContactKinematics k;
  ContactHistory h;
};

// A contact of the lab's scale (5 cm balls, kn ~ 1e5 N/m, dt ~ 1e-5 s) in one of the
// regimes the law branches on.
Case draw(std::mt19937_64& g, int regime) {
  std::uniform_real_distribution<double> u(-1, 1), pos(0.1, 1);
  Case c;
  c.p.kn = 1e5 * pos(g);
  c.p.kt = regime == 6 ? 0.0 : c.p.kn * (0.5 + 0.5 * pos(g));
  c.p.zeta_n = 0.5 * pos(g);
  c.p.zeta_t = 0.5 * pos(g);
  c.p.mu = 0.6 * pos(g);
  ContactKinematics& k = c.k;
  k.n = Vec3(u(g), u(g), u(g)).normalized();
  k.delta = 1e-4 * pos(g);
  k.dt = 1e-5 * pos(g);
  k.m_eff = 0.3 * pos(g);
  k.ra = -0.025 * k.n;
  k.rb = 0.025 * k.n + Vec3(u(g), u(g), u(g)) * 1e-3;
  const Vec3 v(u(g), u(g), u(g));
  k.vn = (regime == 5 ? 3.0 : 0.3) * u(g);  // 5: separating fast, the dashpot pulls
  k.vt = v - v.dot(k.n) * k.n;
  k.v_rel = k.vt + k.vn * k.n;
  const Vec3 t = k.vt.norm() > 0 ? Vec3(k.vt.normalized()) : Vec3(k.n.unitOrthogonal());
  const double stick = c.p.mu * c.p.kn * k.delta / std::max(c.p.kt, 1.0);  // spring length at the cap
  switch (regime) {
    case 0: c.h.xi = 0.3 * stick * t; break;                                         // sticks
    case 1: c.h.xi = 3.0 * stick * t + 1e-3 * stick * k.n; break;                    // slides, off the plane
    case 2: c.h.xi = Vec3::Zero(); break;                                            // a new contact
    case 3: c.h.xi = Vec3(-0.0, 0.0, -0.0); break;                                   // signed zeros kept
    case 4: c.h.xi = 1e-6 * k.n; break;                                              // turned through 90 deg
    default: c.h.xi = stick * (0.5 + pos(g)) * t; break;                             // about the cap
  }
  return c;
}

// What a batch's forces may hold from the batch before: every field must be set anew.
ContactForces stale() {
  const double x = std::nan("");
  ContactForces f;
  f.fn = f.e_n = f.e_t = f.e_r = f.p_n = f.p_t = f.p_r = f.d_n = f.d_t = f.d_r = f.lost_t = f.lost_r = x;
  f.ft = f.ma_t = f.mb_t = f.m_roll = Vec3(x, x, x);
  f.sliding = true;
  return f;
}

void compare_on_random_contacts(double no_tension, double exact) {
  const ContactLaw fused(ContactLawNames{}, params(no_tension, exact));
  const ContactLaw plain(ContactLawNames{}, params(no_tension, exact), false);
  ASSERT_TRUE(fused.is_fused());
  ASSERT_FALSE(plain.is_fused());
  std::mt19937_64 g(7);
  int sliding = 0, sticking = 0, at_cap = 0, tested = 0;
  for (int batch = 0; batch < 4000; ++batch) {
    const int n = 1 + batch % ContactLaw::kBatch;  // every batch size, 1 to 8
    Case c[ContactLaw::kBatch];
    const PairParams* p[ContactLaw::kBatch];
    ContactKinematics k[ContactLaw::kBatch];
    ContactHistory h[ContactLaw::kBatch];
    ContactForces f[ContactLaw::kBatch];
    for (int l = 0; l < n; ++l) {
      c[l] = draw(g, static_cast<int>(g() % 8));
      p[l] = &c[l].p;
      k[l] = c[l].k;
      h[l] = c[l].h;
      f[l] = stale();
    }
    fused.evaluate_batch(n, p, k, h, f);
    for (int l = 0; l < n; ++l) {
      ContactHistory hp = c[l].h;
      ContactForces fp;
      plain.evaluate(c[l].p, c[l].k, hp, fp);
      const std::string d = first_difference(f[l], fp, h[l], hp);
      ASSERT_EQ(d, "") << "batch " << batch << " lane " << l << " of " << n;
      ++tested;
      fp.sliding ? ++sliding : ++sticking;
      const double cap = c[l].p.mu * std::abs(fp.fn);
      if (cap > 0 && std::abs(fp.ft.norm() / cap - 1) < 1e-12) ++at_cap;
    }
  }
  // Every regime was met, not a test of one branch.
  EXPECT_GT(sliding, tested / 10);
  EXPECT_GT(sticking, tested / 10);
  EXPECT_GT(at_cap, 100);
}

TEST(FusedLaw, GivesTheSubModelsBitsOnRandomContacts) { compare_on_random_contacts(0.0, 1.0); }
TEST(FusedLaw, GivesTheSubModelsBitsWithoutExactDampingAndWithNoTension) {
  compare_on_random_contacts(0.0, 0.0);
  compare_on_random_contacts(1.0, 1.0);
}

TEST(FusedLaw, OnlyTheDefaultCompositionHasAKernel) {
  const ContactLaw plain_rolling({"linear", "history", "standard", "epsd"}, params(0, 1));
  EXPECT_FALSE(plain_rolling.is_fused());
  const ContactLaw scaled({"linear", "history", "scaled", "none"}, params(0, 1));
  EXPECT_FALSE(scaled.is_fused());
}

Stepped run(const std::string& scene, bool fused, int steps) {
  MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/" + scene,
                           {"simulation.settle_time=0.05", "drive.ramp_time=0"});
  EXPECT_TRUE(m.law->is_fused());
  if (!fused) m.law = std::make_shared<ContactLaw>(m.law->names(), params(0, 1), false);
  return run_steps(m, steps);
}

void expect_same_run(const char* scene, int steps) {
  const Stepped a = run(scene, true, steps), b = run(scene, false, steps);
  EXPECT_GT(a.s.contacts.size(), 20u);
  EXPECT_TRUE(same_bytes(a.s.x, b.s.x));
  EXPECT_TRUE(same_bytes(a.s.v, b.s.v));
  EXPECT_TRUE(same_bytes(a.s.w, b.s.w));
  EXPECT_TRUE(same_bytes(a.s.q, b.s.q));
  EXPECT_TRUE(same(a.torque_sum, b.torque_sum));
  EXPECT_TRUE(same(a.s.energy.diss_t, b.s.energy.diss_t));
  EXPECT_TRUE(same(a.s.energy.diss_n, b.s.energy.diss_n));
  EXPECT_TRUE(same(a.s.energy.work_in, b.s.energy.work_in));
}

TEST(FusedLaw, Lab3dAndLab2dRunTheSameBytesWithAndWithoutTheKernel) {
  expect_same_run("lab-3d.toml", 1500);  // the charge falling from its lattice, then driven
  expect_same_run("lab-2d.toml", 3000);
}

}  // namespace
}  // namespace millsim::test
