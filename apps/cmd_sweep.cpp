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
  bool retry_failed = false, quiet = false;
};

int sweep_main(const SweepArgs& a) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_sweep_signal);
  const sweep::World w = sweep::init_world();
  struct Finalize {
    sweep::World w;
    ~Finalize() { sweep::finalize_world(w); }
  } fin{w};
  if (w.rank > 0) {
    sweep::serve(w, &g_stop);
    return 0;
  }
  std::unique_ptr<sweep::Session> s;
  try {
    sweep::SessionOptions o{a.out, a.workers, a.retry_failed, a.quiet};
    s = std::make_unique<sweep::Session>(w, sweep::load_plan(a.plan), o, "sweep", &g_stop);
  } catch (...) {
    // The other ranks wait for work; they must be let go before rank 0 exits.
    sweep::Scheduler(w, 0, nullptr, true).release();
    throw;
  }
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

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a sweep plan's runs into a catalogued directory (docs/sweep-format.md)");
  cmd->add_option("plan", a->plan, "Sweep plan (TOML), e.g. scenes/sweep-lab-2d.toml")->required();
  cmd->add_option("--out,-o", a->out, "Sweep directory: catalogue.sqlite and runs/; run again to resume")->required();
  cmd->add_option("--workers,-j", a->workers,
                  "Runs at once on this machine (default: the cores; under mpirun rank 0 only schedules)");
  cmd->add_flag("--retry-failed", a->retry_failed, "Run the failed runs again too");
  cmd->add_flag("--quiet,-q", a->quiet, "No progress line");
  cmd->callback([a] {
    const int rc = sweep_main(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace millsim::apps
