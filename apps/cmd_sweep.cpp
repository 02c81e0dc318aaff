// millsim sweep PLAN.toml --out DIR [--workers N] [--retry-failed] [--quiet]
// The same command under `mpirun -np K` spreads the runs over the ranks.
#include <csignal>
#include <cstdio>

#include "commands.hpp"
#include "core/error.hpp"
#include "sweep/session.hpp"

namespace millsim::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_sweep_signal(int) { g_stop.store(true); }

struct SweepArgs {
  std::string plan, out;
  int workers = -1;
  bool retry_failed = false, quiet = false, dry_run = false;
};

// What the plan would run, checked as a sweep checks it, with nothing written.
int dry_run(const std::string& path) {
  const sweep::SweepPlan plan = sweep::load_plan(path);
  (void)sweep::load_target(plan);
  const auto points = sweep::design_points(plan);
  std::printf("millsim sweep: %s: %zu points x %zu seeds = %zu runs of %s\n", path.c_str(), points.size(),
              plan.seeds.size(), points.size() * plan.seeds.size(), plan.scene.c_str());
  for (std::size_t i = 0; i < std::min<std::size_t>(points.size(), 5); ++i) {
    std::printf("  point %zu:", i + 1);
    for (const auto& o : sweep::run_overrides(plan, points[i], plan.seeds.front())) std::printf(" --set %s", o.c_str());
    std::printf("\n");
  }
  if (points.size() > 5) std::printf("  ... %zu more\n", points.size() - 5);
  return 0;
}

int coordinate(const sweep::World& w, const SweepArgs& a) {
  const sweep::SessionOptions o{a.out, a.workers, a.retry_failed, a.quiet};
  const auto s = std::make_unique<sweep::Session>(w, sweep::load_plan(a.plan), o, "sweep", &g_stop);
  const sweep::Counts c = s->run_points(sweep::design_points(s->plan()), "design");
  s->scheduler().release();
  std::printf("millsim sweep: %s -> %s: %d of %d runs done, %d failed%s\n", a.plan.c_str(),
              s->catalogue().path().c_str(), c.done, c.total, c.failed,
              g_stop.load() ? "; interrupted: run the same command again to go on" : "");
  if (c.failed > 0)
    std::printf("  failed runs: sqlite3 %s \"SELECT run, error FROM runs WHERE status = 'failed'\"\n",
                s->catalogue().path().c_str());
  if (g_stop.load()) return 130;
  return c.failed > 0 ? 3 : 0;
}

int sweep_main(const SweepArgs& a) {
  if (a.dry_run) return dry_run(a.plan);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_sweep_signal);
  return sweep::run_world(&g_stop, [&](const sweep::World& w) { return coordinate(w, a); });
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a sweep plan's runs into a catalogued directory (docs/sweep-format.md)");
  cmd->add_option("plan", a->plan, "Sweep plan (TOML), e.g. scenes/sweep-lab-2d.toml")->required();
  cmd->add_option("--out,-o", a->out, "Sweep directory: catalogue.sqlite and runs/; run again to resume");
  cmd->add_option("--workers,-j", a->workers,
                  "Runs at once on this machine (default: the cores; under mpirun rank 0 only schedules)");
  cmd->add_flag("--retry-failed", a->retry_failed, "Run the failed runs again too");
  cmd->add_flag("--quiet,-q", a->quiet, "No progress line");
  cmd->add_flag("--dry-run", a->dry_run, "Check the plan and list its runs; run nothing, write nothing");
  cmd->callback([a] {
    if (a->out.empty() && !a->dry_run) throw CLI::RequiredError("--out");
    const int rc = sweep_main(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace millsim::apps
