// millsim sweep: designs, the catalogue, resuming after SIGKILL, MPI against the
// pool, failing runs, bad plans (docs/sweep-format.md).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include "sweep/plan.hpp"
#include "test_catalogue.hpp"
#include "test_io.hpp"

namespace millsim::test {
namespace {

const std::string kScene = std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-2d.toml";
const std::string kTarget = std::string(MILLSIM_SOURCE_DIR) + "/data/thesis/thesis-data.json#in_situ_2d";

// Short lab-2d runs (1.3 s simulated, about a second each): enough to exercise the
// machinery, not a measurement.
std::string plan_text(const std::string& factors, const std::string& extra = "") {
  return "scene = \"" + kScene + "\"\n" +
         "set = [\"simulation.duration=1.0\", \"simulation.settle_time=0.3\", \"measure.from=0.5\"]\n" + extra +
         "\n[measure]\nbody = \"disk_1\"\ntarget = \"" + kTarget + "\"\n" + factors;
}

const std::string kFactors6 =
    "[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.2, 0.5]\nlevels = 2\n"
    "[[factors]]\nkey = \"drive.speed_percent_critical\"\nvalues = [38.0, 50.0, 60.0]\n";

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The catalogue's rows without what depends on the clock or the machine.
std::vector<std::string> rows(const std::string& db) {
  return query_rows(db, "SELECT run, point, seed, status, overrides, scene_hash, measure, verdict, model_order, "
                        "overlaps, objective FROM runs ORDER BY run");
}

// -1 while the catalogue does not exist yet.
int count(const std::string& db, const std::string& where) {
  const auto r = query_rows(db, "SELECT count(*) FROM runs WHERE " + where);
  return r.empty() ? -1 : std::stoi(r.front());
}

TEST(SweepDesign, GridVariesTheLastFactorFastestAndSobolGrowsByPrefix) {
  TempDir d;
  write(d / "grid.toml", plan_text(kFactors6));
  const sweep::SweepPlan g = sweep::load_plan(d / "grid.toml");
  const auto pts = sweep::design_points(g);
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_DOUBLE_EQ(pts[0].values[0].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(pts[1].values[1].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(pts[3].values[0].get<double>(), 0.5);
  EXPECT_EQ(sweep::run_overrides(g, pts[1], 7).back(), "simulation.seed=7");
  EXPECT_EQ(sweep::run_overrides(g, pts[1], 7)[3], "interactions.*.friction=0.2");

  const std::string sob = "[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.1, 0.5]\n"
                          "[[factors]]\nkey = \"interactions.*.kn\"\nrange = [5e3, 2.5e4]\nscale = \"log\"\n"
                          "[design]\nkind = \"sobol\"\npoints = ";
  write(d / "s8.toml", plan_text(sob + "8\n"));
  write(d / "s16.toml", plan_text(sob + "16\n"));
  const auto a = sweep::design_points(sweep::load_plan(d / "s8.toml"));
  const auto b = sweep::design_points(sweep::load_plan(d / "s16.toml"));
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), 16u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a[i].values, b[i].values);
  for (const auto& p : b) {
    EXPECT_GE(p.values[1].get<double>(), 5e3);
    EXPECT_LE(p.values[1].get<double>(), 2.5e4);
  }
  // Sobol's first 2^k points put exactly 2^(k-1) in each half of every axis.
  int low = 0;
  for (const auto& p : b) low += p.unit[0] < 0.5;
  EXPECT_EQ(low, 8);
}

TEST(SweepDesign, LatinHypercubeFillsEveryStratumOnce) {
  TempDir d;
  write(d / "lhs.toml", plan_text("[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.1, 0.5]\n"
                                  "[[factors]]\nkey = \"interactions.*.damping_n\"\nrange = [0.1, 0.6]\n"
                                  "[design]\nkind = \"lhs\"\npoints = 10\nseed = 3\n"));
  const auto pts = sweep::design_points(sweep::load_plan(d / "lhs.toml"));
  ASSERT_EQ(pts.size(), 10u);
  for (int k = 0; k < 2; ++k) {
    std::set<int> strata;
    for (const auto& p : pts) strata.insert(static_cast<int>(p.unit[k] * 10));
    EXPECT_EQ(strata.size(), 10u) << "factor " << k;
  }
}

TEST(SweepCli, BadPlansAreRefusedBeforeAnyRun) {
  TempDir d;
  struct Case {
    std::string name, text, expect;
  };
  const std::vector<Case> cases = {
      {"unknown_key", plan_text("[[factors]]\nkey = \"contact.no_such\"\nvalues = [1.0]\n"), "contact.no_such"},
      {"out_of_range", plan_text("[[factors]]\nkey = \"interactions.*.damping_n\"\nrange = [0.5, 1.5]\nlevels = 2\n"),
       "damping_n"},
      {"empty_design", plan_text("[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.1, 0.5]\n"
                                 "[design]\nkind = \"sobol\"\npoints = 0\n"),
       "design.points"},
      {"no_section", "scene = \"" + kScene + "\"\n[measure]\ntarget = \"" + std::string(MILLSIM_SOURCE_DIR) +
                         "/data/thesis/thesis-data.json#no_such_table\"\n[[factors]]\nkey = \"interactions.*.friction\"\nvalues = [0.3]\n",
       "measure.target"},
      {"plan_typo", plan_text("[[factors]]\nkey = \"interactions.*.friction\"\nvalues = [0.3]\nlevel = 3\n"),
       "factors.0.level"},
  };
  for (const Case& c : cases) {
    write(d / (c.name + ".toml"), c.text);
    const CliResult r = run_millsim(d, "sweep " + d / (c.name + ".toml") + " --out " + d / (c.name + "-out"));
    EXPECT_EQ(r.rc, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.name + ".toml"), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(d / (c.name + "-out/catalogue.sqlite"))) << c.name;
  }
}

TEST(SweepCli, ResumesAfterSigkillWithTheSameCatalogueAsAnUninterruptedSweep) {
  TempDir d;
  write(d / "plan.toml", plan_text(kFactors6));
  const CliResult whole = run_millsim(d, "sweep " + d / "plan.toml" + " --out " + d / "whole -j2 -q");
  ASSERT_EQ(whole.rc, 0) << whole.err;
  ASSERT_EQ(count(d / "whole/catalogue.sqlite", "status = 'done'"), 6);

  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(MILLSIM_BINARY, MILLSIM_BINARY, "sweep", (d / "plan.toml").c_str(), "--out", (d / "cut").c_str(), "-j2",
            "-q", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Killed once some runs are done and others are running, so both kinds of row are cut.
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    if (count(d / "cut/catalogue.sqlite", "status = 'done'") >= 2 && count(d / "cut/catalogue.sqlite", "status = 'running'") >= 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  const int done_at_kill = count(d / "cut/catalogue.sqlite", "status = 'done'");
  EXPECT_GE(done_at_kill, 2);
  EXPECT_LT(done_at_kill, 6);
  const CliResult again = run_millsim(d, "sweep " + d / "plan.toml" + " --out " + d / "cut -j2 -q");
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_EQ(rows(d / "cut/catalogue.sqlite"), rows(d / "whole/catalogue.sqlite"));
  // Finished runs were not run again: each done-at-kill run has one attempt.
  EXPECT_GE(count(d / "cut/catalogue.sqlite", "attempts = 1"), done_at_kill);
  // No partial file is left or counted.
  for (const auto& e : std::filesystem::directory_iterator(d / "cut/runs"))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  // The same command on a finished sweep runs nothing.
  const CliResult idle = run_millsim(d, "sweep " + d / "plan.toml" + " --out " + d / "cut -j2 -q");
  EXPECT_EQ(idle.rc, 0);
  EXPECT_EQ(count(d / "cut/catalogue.sqlite", "attempts > 2"), 0);
}

TEST(SweepCli, PlanChangesAreRefusedUnlessTheyOnlyAddPoints) {
  TempDir d;
  const std::string f = "[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.2, 0.5]\n[design]\nkind = \"sobol\"\npoints = ";
  write(d / "p.toml", plan_text(f + "2\n"));
  ASSERT_EQ(run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q").rc, 0);
  write(d / "p.toml", plan_text(f + "3\n"));  // a longer Sobol sequence: the same two points and one more
  const CliResult more = run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q");
  EXPECT_EQ(more.rc, 0) << more.err;
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "status = 'done'"), 3);
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "attempts = 1"), 3);
  write(d / "p.toml", plan_text(f + "3\n", "seeds = [1, 2]\n"));  // more seeds: more runs of the same points
  EXPECT_EQ(run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q").rc, 0);
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "status = 'done'"), 6);

  write(d / "p.toml", "scene = \"" + kScene + "\"\nset = [\"simulation.duration=2.0\"]\n" + f + "3\n");
  const CliResult changed = run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q");
  EXPECT_EQ(changed.rc, 2);
  EXPECT_NE(changed.err.find("differs from the plan"), std::string::npos) << changed.err;
  write(d / "p.toml", plan_text("[[factors]]\nkey = \"interactions.*.friction\"\nrange = [0.3, 0.5]\n[design]\nkind = \"sobol\"\npoints = 3\n"));
  const CliResult moved = run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q");
  EXPECT_EQ(moved.rc, 2);
  EXPECT_NE(moved.err.find("may only add points"), std::string::npos) << moved.err;
}

TEST(SweepCli, AFailingRunIsRecordedAndDoesNotStopTheOthers) {
  TempDir d;
  // kn = 20 N/m lets the charge fall through the liner: the health watch stops that run.
  write(d / "p.toml", plan_text("[[factors]]\nkey = \"interactions.*.kn\"\nvalues = [1.0e4, 20.0]\n"));
  const CliResult r = run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "status = 'done'"), 1);
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "status = 'failed' AND error LIKE '%left the mill%'"), 1);
  EXPECT_EQ(run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q").rc, 3);
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "attempts = 1"), 2);  // not retried
  EXPECT_EQ(run_millsim(d, "sweep " + d / "p.toml" + " --out " + d / "s -q --retry-failed").rc, 3);
  EXPECT_EQ(count(d / "s/catalogue.sqlite", "status = 'failed' AND attempts = 2"), 1);

  const CliResult rep = run_millsim(d, "sweep-report " + d / "s");
  ASSERT_EQ(rep.rc, 0) << rep.err;
  const std::string csv = read_text(d / "s/report/runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("interactions.*.kn"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(d / "s/report/model_order.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(d / "s/report/E_r_mean_vs_interactions___kn.png"), 1000u);
}

TEST(SweepCli, MpiRanksGiveThePoolsMeasurands) {
  if (std::system("command -v mpirun > /dev/null") != 0) GTEST_SKIP() << "mpirun not installed";
  TempDir d;
  write(d / "plan.toml", plan_text("[[factors]]\nkey = \"drive.speed_percent_critical\"\nvalues = [38.0, 50.0, 60.0]\n"));
  const CliResult pool = run_millsim(d, "sweep " + d / "plan.toml" + " --out " + d / "pool -j2 -q");
  ASSERT_EQ(pool.rc, 0) << pool.err;
  // CI runs as root, which Open MPI refuses unless told; containers often forbid the
  // cross-process memory reads of its shared-memory transport's large-message path.
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                          "OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --oversubscribe -np 3 " +
                          std::string(MILLSIM_BINARY) + " sweep " + d / "plan.toml" + " --out " + d / "mpi -q > " +
                          d / "mpi.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(d / "mpi.txt");
  EXPECT_EQ(rows(d / "mpi/catalogue.sqlite"), rows(d / "pool/catalogue.sqlite"));
  EXPECT_EQ(count(d / "mpi/catalogue.sqlite", "worker LIKE '%rank1%' OR worker LIKE '%rank2%'"), 3);
}

}  // namespace
}  // namespace millsim::test
