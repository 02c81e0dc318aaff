// Claim 7: the energy ledger. Each book is summed from the sub-models' own
// dissipation at every contact and the integrator line from its closed forms
// (docs/equations.md, Energy books); the drive's work is summed from the motor
// torque. So the balance
//   work_in = dE_kin + dE_pot + d(elastic) + books + integrator
// compares two sides computed apart, and it must fail for a law whose forces
// do not match its own account. Shown here by running two broken laws.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/registry.hpp"
#include "dynamics/energy.hpp"
#include "fixtures.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"

namespace millsim::test {
namespace {

// What the ledger says at every output sample.
struct LedgerTrace final : RunObserver {
  struct Row {
    double t, work_in, balance, diss_n, diss_t, diss_r, diss_torque, integrator;
  };
  std::vector<Row> rows;
  void on_output(const MillModel& m, const MillState& s, const IntervalMeans&) override {
    const EnergyLedger& e = s.energy;
    rows.push_back({s.time, e.work_in, balance_error(m, s), e.diss_n, e.diss_t, e.diss_r, e.diss_torque,
                    e.integrator()});
  }
  void on_instrumented(const MillModel&, const MillState&) override {}
};

struct Verdict {
  double worst_balance = 0;   // J, largest |balance error| over the samples
  std::string decreasing;     // first book that went down between two samples ("" if none)
};

// The same check for the lab runs (which must pass) and the broken laws (which must not).
Verdict judge(const LedgerTrace& tr, bool rolling_must_increase = true) {
  Verdict v;
  for (std::size_t i = 0; i < tr.rows.size(); ++i) {
    const auto& r = tr.rows[i];
    v.worst_balance = std::max(v.worst_balance, std::abs(r.balance));
    if (i == 0 || !v.decreasing.empty()) continue;
    const auto& p = tr.rows[i - 1];
    if (r.diss_n < p.diss_n) v.decreasing = "normal at t = " + std::to_string(r.t);
    // The tangential book over ten samples: within one, a sliding contact's
    // kt xi_new.(xi_trial - xi_new)/dt is negative when its dashpot pulls against the
    // slip (docs/numerics.md, Energy ledger), and a 10 ms interval can end below its start.
    else if (i >= 10 && r.diss_t < tr.rows[i - 10].diss_t)
      v.decreasing = "tangential at t = " + std::to_string(r.t) + " by " + std::to_string(tr.rows[i - 10].diss_t - r.diss_t) +
                     " J over ten samples";
    else if (rolling_must_increase && r.diss_r < p.diss_r) v.decreasing = "rolling at t = " + std::to_string(r.t);
  }
  return v;
}

LedgerTrace run_scene(const std::string& scene, std::vector<std::string> sets) {
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/" + scene, sets);
  MillState s = initial_state(m);
  Workspace ws(m);
  LedgerTrace tr;
  run_simulation(m, s, ws, &tr, RunControl{});
  return tr;
}

struct Case {
  std::string scene;
  std::vector<std::string> sets;
};

class Ledger : public ::testing::TestWithParam<Case> {};

TEST_P(Ledger, BalancesWithinAThousandthOfTheWorkAndEveryBookGrows) {
  const Case& c = GetParam();
  LedgerTrace tr = run_scene(c.scene, c.sets);
  ASSERT_GT(tr.rows.size(), 10u);
  const auto& end = tr.rows.back();
  ASSERT_GT(end.work_in, 1.0) << "the drive must do real work";
  const bool cdt = std::find(c.sets.begin(), c.sets.end(), "contact.rolling=\"cdt\"") != c.sets.end();
  // cdt brakes a wall contact's own spin, not its spin relative to the liner, so
  // its book may fall; the balance must still close (docs/equations.md).
  const Verdict v = judge(tr, !cdt);
  EXPECT_LT(v.worst_balance, 1e-3 * end.work_in) << "work_in " << end.work_in << " J";
  EXPECT_EQ(v.decreasing, "");
  EXPECT_GT(end.diss_n, 0.0);
  EXPECT_GT(end.diss_t, 0.0);
  const bool rolling = std::find_if(c.sets.begin(), c.sets.end(), [](const std::string& s) {
                         return s.rfind("contact.rolling=", 0) == 0;
                       }) != c.sets.end();
  if (rolling) EXPECT_GT(std::abs(end.diss_r), 0.0);
  else EXPECT_EQ(end.diss_r, 0.0);
  const bool scaled = std::find(c.sets.begin(), c.sets.end(), "contact.torque=\"scaled\"") != c.sets.end();
  if (scaled) EXPECT_GT(std::abs(end.diss_torque), 1e-3 * end.work_in);
  else EXPECT_EQ(end.diss_torque, 0.0);
  RecordProperty("balance_over_work", std::to_string(v.worst_balance / end.work_in));
  RecordProperty("integrator_over_work", std::to_string(end.integrator / end.work_in));
  RecordProperty("torque_book_over_work", std::to_string(end.diss_torque / end.work_in));
  std::printf("[ledger] %s: work_in %.4g J, worst balance %.3g of it, integrator %.3g, books n %.4g t %.4g r %.4g torque %.4g J\n",
              c.scene.c_str(), end.work_in, v.worst_balance / end.work_in, end.integrator / end.work_in, end.diss_n,
              end.diss_t, end.diss_r, end.diss_torque);
}

std::vector<Case> cases() {
  const std::vector<std::vector<std::string>> models = {
      {},
      {"contact.torque=\"scaled\"", "contact.alpha=0.5"},
      {"contact.tangential=\"spring_cap\""},
      {"contact.rolling=\"constant\"", "interactions.*.rolling_friction=0.05"},
      {"contact.rolling=\"epsd\"", "interactions.*.rolling_friction=0.05"},
      {"contact.rolling=\"cdt\"", "interactions.*.rolling_friction=0.05"},
  };
  std::vector<Case> out;
  for (const auto& mset : models) {
    Case c2{"lab-2d.toml", {"simulation.duration=4", "simulation.settle_time=0.5"}};
    Case c3{"lab-3d.toml", {"simulation.duration=1.2", "simulation.settle_time=0.4"}};
    for (const auto& s : mset) {
      c2.sets.push_back(s);
      c3.sets.push_back(s);
    }
    out.push_back(c2);
    out.push_back(c3);
  }
  return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  static const char* models[] = {"standard", "scaled", "spring_cap", "constant", "epsd", "cdt"};
  const std::string scene = info.param.scene.substr(0, info.param.scene.find('.'));
  std::string n = std::string(info.index % 2 ? "lab3d_" : "lab2d_") + models[info.index / 2];
  (void)scene;
  return n;
}

INSTANTIATE_TEST_SUITE_P(EveryModel, Ledger, ::testing::ValuesIn(cases()), case_name);

// Two laws that break energy, registered here only. "test_antidamping" pushes
// with +c v_n but books c v_n^2 as dissipated: its account does not match its
// force, so the balance must fail. "test_negative_dashpot" books its -c v_n^2
// honestly: the balance closes, but the normal book falls.
class Antidamping final : public NormalModel {
 public:
  void apply(const PairParams& p, const ContactKinematics& k, ContactForces& f) const override {
    const double cn = 2 * p.zeta_n * std::sqrt(k.m_eff * p.kn);
    f.fn = p.kn * k.delta + cn * k.vn;
    f.e_n = 0.5 * p.kn * k.delta * k.delta;
    f.p_n = -p.kn * k.delta * k.vn;
    f.d_n = cn * k.vn * k.vn;
  }
};
class NegativeDashpot final : public NormalModel {
 public:
  void apply(const PairParams& p, const ContactKinematics& k, ContactForces& f) const override {
    const double cn = -2 * p.zeta_n * std::sqrt(k.m_eff * p.kn);
    f.fn = p.kn * k.delta - cn * k.vn;
    f.e_n = 0.5 * p.kn * k.delta * k.delta;
    f.p_n = -p.kn * k.delta * k.vn;
    f.d_n = -(f.fn - p.kn * k.delta) * k.vn;
  }
};
const bool reg_a = register_model<NormalModel>("test_antidamping", [](const ParamFn&) { return std::make_unique<Antidamping>(); });
const bool reg_b = register_model<NormalModel>("test_negative_dashpot", [](const ParamFn&) { return std::make_unique<NegativeDashpot>(); });

// A ball dropped on a floor and pushed sideways, for 2 s (it bounces, slides,
// then rolls): a check with no drive, whose scale is the energy of the drop.
LedgerTrace bounce(const std::string& normal, double& scale) {
  ModelSpec spec;
  spec.bodies = {sphere(0.05, 1.17)};
  spec.parts = {floor_mesh(3.0)};
  spec.pair = pair(1e4, 0.1, 0.3);
  spec.law.normal = normal;
  // "history" books a negative slip at an impact's first step (test_tangential.cpp);
  // spring_cap's slip only shrinks its spring, so the tangential book must grow.
  spec.law.tangential = "spring_cap";
  const MillModel m = make_model(spec);
  MillState s = state_at(m, {Vec3(0, 0.2, 0)});
  s.time = 0;
  s.v[0] = Vec3(0.5, 0, 0);
  s.energy.kinetic0 = kinetic_translational(m, s);
  s.energy.potential0 = potential(m, s);
  scale = 1.17 * 9.81 * 0.15;  // J, the drop from 0.2 m to the resting height 0.05 m
  Workspace ws(m);
  LedgerTrace tr;
  const int steps = static_cast<int>(2.0 / m.dt);
  for (int k = 0; k < steps; ++k) {
    step(m, s, ws);
    if (k % 20 == 0) tr.on_output(m, s, IntervalMeans{});
  }
  return tr;
}

TEST(LedgerCatchesBrokenLaws, HonestLinearLawPassesTheSameCheck) {
  double scale = 0;
  const Verdict v = judge(bounce("linear", scale));
  EXPECT_LT(v.worst_balance, 1e-9 * scale);
  EXPECT_EQ(v.decreasing, "");
}

TEST(LedgerCatchesBrokenLaws, ALawThatPushesWhereItBooksALossFailsTheBalance) {
  double scale = 0;
  const Verdict v = judge(bounce("test_antidamping", scale));
  EXPECT_GT(v.worst_balance, 0.1 * scale) << "the balance did not see energy created by the law";
}

TEST(LedgerCatchesBrokenLaws, ANegativeDashpotMakesTheNormalBookFall) {
  double scale = 0;
  const LedgerTrace tr = bounce("test_negative_dashpot", scale);
  const Verdict v = judge(tr);
  EXPECT_LT(v.worst_balance, 1e-9 * scale) << "an honest account must still balance";
  EXPECT_EQ(v.decreasing.rfind("normal", 0), 0u) << "got '" << v.decreasing << "'";
}

}  // namespace
}  // namespace millsim::test
