// Claim 7: on lab-2d over 10 s, for every torque model (and the LIGGGHTS-style
// tangential law), the drive's work equals
// the change of kinetic + potential + stored elastic energy plus what the
// contacts dissipated, within 1 % of the work.
#include <gtest/gtest.h>

#include "dynamics/energy.hpp"
#include "dynamics/initial_state.hpp"
#include "scene/load_scene.hpp"
#include "sim/simulation.hpp"

namespace millsim::test {
namespace {

class EnergyBalance : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(EnergyBalance, WorkInEqualsEnergyChangePlusDissipation) {
  std::vector<std::string> sets = {"simulation.duration=10", "simulation.settle_time=1"};
  for (const auto& s : GetParam()) sets.push_back(s);
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml", sets);
  MillState s = initial_state(m);
  Workspace ws(m);
  run_simulation(m, s, ws, nullptr, RunControl{});
  const EnergyLedger& e = s.energy;
  ASSERT_GT(e.work_in, 10.0) << "the drive must do real work";
  EXPECT_LT(std::abs(balance_error(m, s)), 0.01 * e.work_in)
      << "work_in " << e.work_in << " J, dissipated " << e.dissipated() << " J";
  EXPECT_GT(e.diss_n, 0.0);
  if (m.law->names().torque == "standard") {
    EXPECT_GT(e.diss_t, 0.0);
  }
  if (m.law->names().rolling != "none") {
    EXPECT_GT(e.diss_r, 0.0);
  }
  RecordProperty("relative_error", std::to_string(balance_error(m, s) / e.work_in));
}

INSTANTIATE_TEST_SUITE_P(
    TorqueModels, EnergyBalance,
    ::testing::Values(std::vector<std::string>{"contact.torque=\"standard\""},
                      std::vector<std::string>{"contact.torque=\"scaled\"", "contact.alpha=0.5"},
                      std::vector<std::string>{"contact.rolling=\"constant\"", "interactions.0.rolling_friction=0.05",
                                               "interactions.1.rolling_friction=0.05"},
                      std::vector<std::string>{"contact.rolling=\"epsd\"", "interactions.0.rolling_friction=0.05",
                                               "interactions.1.rolling_friction=0.05"},
                      std::vector<std::string>{"contact.rolling=\"cdt\"", "interactions.0.rolling_friction=0.05",
                                               "interactions.1.rolling_friction=0.05"},
                      std::vector<std::string>{"contact.tangential=\"spring_cap\""}));

}  // namespace
}  // namespace millsim::test
