// millsim compare-configs PLAN.toml --out DIR [--workers N] [--report-only] [--quiet]
// One speed sweep per configuration through the sweep engine (pool or `mpirun -np K`),
// resumable, then the report (docs/2d-vs-3d.md).
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "configs/report.hpp"
#include "core/error.hpp"
#include "io/atomic_text.hpp"
#include "output_path.hpp"
#include "sweep/session.hpp"

namespace millsim::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_configs_signal(int) { g_stop.store(true); }

struct ConfigsArgs {
  std::string plan, out;
  int workers = -1;
  bool report_only = false, quiet = false, retry_failed = false;
};

void write_plan(const std::string& path, const std::string& text) {
  try {
    io::write_text_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

int coordinate(const sweep::World& w, const ConfigsArgs& a) {
  const configs::ComparePlan plan = configs::load_compare_plan(a.plan);
  std::vector<std::unique_ptr<sweep::Session>> sessions;  // alive to the end: each holds the ranks
  std::map<std::string, std::vector<configs::RunValues>> runs;
  int failed = 0;
  for (const configs::Config& c : plan.configs) {
    const std::string dir = a.out + "/configs/" + c.name;
    const std::string plan_file = dir + "/plan.toml";
    std::filesystem::create_directories(dir);
    const std::string text = configs::sweep_plan_text(c, plan);
    write_plan(plan_file, text);
    sweep::SweepPlan sp = sweep::load_plan_text(text, plan_file, std::filesystem::absolute(dir).string());
    sessions.push_back(std::make_unique<sweep::Session>(w, std::move(sp), sweep::SessionOptions{dir, a.workers, a.retry_failed, a.quiet},
                                                        "sweep", &g_stop));
    sweep::Session& s = *sessions.back();
    if (!a.report_only) {
      if (!a.quiet)
        std::fprintf(stderr, "millsim compare-configs: %s (%s): %zu speeds x %d seeds\n", c.name.c_str(), c.scene.c_str(),
                     c.speeds.size(), c.seeds);
      const sweep::Counts n = s.run_points(sweep::design_points(s.plan()), "design");
      failed += n.failed;
      if (g_stop.load()) break;
    }
    runs[c.name] = configs::collect(c, s.catalogue());
  }
  if (!sessions.empty()) sessions.back()->scheduler().release();
  if (g_stop.load()) {
    std::printf("millsim compare-configs: interrupted: run the same command again to go on\n");
    return 130;
  }
  const nlohmann::json r = configs::write_report(plan, runs, a.out + "/report");
  std::printf("millsim compare-configs: %s -> %s/report\n", a.plan.c_str(), a.out.c_str());
  for (const auto& c : r["configs"]) {
    std::printf("  %-16s %4d runs", c["name"].get<std::string>().c_str(), c["runs"].get<int>());
    for (const auto& [k, t] : c["transitions"].items()) {
      const auto& s = t["speed_percent"];
      std::printf("  %s %s", k.c_str(), s.is_null() ? "-" : (std::to_string(static_cast<int>(std::lround(s.get<double>()))) + "%").c_str());
    }
    std::printf("\n");
  }
  if (failed > 0) std::printf("  %d runs failed (see OUT/configs/NAME/catalogue.sqlite)\n", failed);
  return failed > 0 ? 3 : 0;
}

}  // namespace

void add_compare_configs_command(CLI::App& app) {
  auto a = std::make_shared<ConfigsArgs>();
  CLI::App* cmd = app.add_subcommand("compare-configs", "Mill configurations side by side over a speed series (docs/2d-vs-3d.md)");
  cmd->add_option("plan", a->plan, "Comparison plan (TOML), e.g. scenes/compare-configs-lab.toml")->required();
  cmd->add_option("--out,-o", a->out, "Study folder: configs/NAME/ (one sweep each) and report/; run again to resume")->required();
  cmd->add_option("--workers,-j", a->workers, "Runs at once on this machine (default: the cores; under mpirun rank 0 only schedules)");
  cmd->add_flag("--report-only", a->report_only, "Report on the runs done so far; run nothing");
  cmd->add_flag("--retry-failed", a->retry_failed, "Run the failed runs again too");
  cmd->add_flag("--quiet,-q", a->quiet, "No progress line");
  cmd->callback([a] {
    check_output_path("--out", a->out, {a->plan}, OutputKind::Folder);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_configs_signal);
    const int rc = sweep::run_world(&g_stop, [&](const sweep::World& w) { return coordinate(w, *a); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace millsim::apps
