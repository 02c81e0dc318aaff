// millsim calibrate PLAN.toml --target LAB|FILE.json#section --budget N --out DIR
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "core/error.hpp"
#include "measure/json_file.hpp"
#include "plots/gnuplot.hpp"
#include "sweep/calibrate.hpp"

namespace millsim::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_calibrate_signal(int) { g_stop.store(true); }

struct CalibrateArgs {
  std::string plan, target, out;
  int budget = 0, workers = -1, replicates = 4;
  std::uint64_t seed = 1;
  bool quiet = false;
};

void figures(const nlohmann::json& c, const std::string& dir) {
  plots::Curve a{"runs valid for the first k measurands (thesis order)", {}, {}, "linespoints lw 2 pt 7"};
  plots::Curve b{"runs with any k measurands valid", {}, {}, "linespoints lw 2 pt 5"};
  for (int k = 1; k <= 8; ++k) {
    a.x.push_back(k);
    a.y.push_back(c["valid_runs_leading"][k - 1].get<double>());
    b.x.push_back(k);
    b.y.push_back(c["valid_runs_any"][k - 1].get<double>());
  }
  plots::line_plot(dir + "/model_order.png", "Calibration: valid runs against the number of measurands",
                   "measurands k", "runs", {a, b});
  plots::Curve t{"best objective so far", {}, {}, "linespoints lw 2 pt 7"};
  for (const auto& e : c["best_objective_by_runs"])
    if (!e[1].is_null()) {
      t.x.push_back(e[0].get<double>());
      t.y.push_back(std::log10(e[1].get<double>()));
    }
  plots::line_plot(dir + "/objective_trace.png", "Calibration: the best point's objective against runs spent",
                   "runs", "log10 objective (sum of squared standardized differences)", {t});
}

int coordinate(const sweep::World& w, const CalibrateArgs& a) {
  std::unique_ptr<sweep::Session> s;
  const sweep::CalibrateOptions o{a.budget, a.seed, a.replicates};
  {
    sweep::SweepPlan plan = sweep::load_plan(a.plan);
    if (!a.target.empty()) {
      const auto hash = a.target.find('#');
      const std::string file = a.target.substr(0, hash);
      plan.measure.target = std::filesystem::absolute(file).lexically_normal().string() +
                            (hash == std::string::npos ? "" : a.target.substr(hash));
      plan.canonical["measure"]["target"] = plan.measure.target;
    }
    if (plan.measure.target.empty()) throw InputError(a.plan + ": calibrate needs --target or measure.target");
    for (std::size_t i = 0; i < plan.factors.size(); ++i)
      if (!plan.factors[i].is_range())
        throw InputError(a.plan + ": factors." + std::to_string(i) + ": calibrate searches ranges; " +
                         plan.factors[i].key + " gives a list (sweep it, or give range = [lo, hi])");
    if (plan.design.kind != sweep::DesignKind::Sobol && plan.design.kind != sweep::DesignKind::Lhs)
      throw InputError(a.plan + ": design.kind: calibrate starts from a \"sobol\" or \"lhs\" design");
    if (a.budget < 2) throw InputError("--budget " + std::to_string(a.budget) + ": must be at least 2 runs");
    const std::size_t start = sweep::design_points(plan).size() * plan.seeds.size() +
                              std::max<std::size_t>(a.replicates, plan.seeds.size()) - plan.seeds.size();
    if (static_cast<int>(start) > a.budget)
      throw InputError(a.plan + ": design.points: the start (" + std::to_string(start) +
                       " runs with the replicates) exceeds --budget " +
                       std::to_string(a.budget));
    sweep::SessionOptions so{a.out, a.workers, false, a.quiet};
    s = std::make_unique<sweep::Session>(w, std::move(plan), so, "calibration", &g_stop);
  }
  const nlohmann::json c = sweep::calibrate(*s, o);
  s->scheduler().release();
  const std::string dir = a.out + "/calibration";
  std::filesystem::create_directories(dir);
  measure::write_json(a.out + "/calibration.json", c);
  figures(c, dir);
  std::printf("millsim calibrate: %s against %s: %d runs of a budget of %d, %zu points\n", a.plan.c_str(),
              c["target"].get<std::string>().c_str(), c["runs"].get<int>(), a.budget, c["points"].get<std::size_t>());
  for (const auto& b : c["best"]) {
    std::printf("  point %-4lld objective %-10.4g model order %d, %d of %zu overlap  ",
                static_cast<long long>(b["point"].get<std::int64_t>()), b["objective"].get<double>(),
                b["model_order"].get<int>(), b["overlaps"].get<int>(), c["measurands"].size());
    for (const auto& [k, v] : b["factors"].items()) std::printf(" %s=%s", k.c_str(), v.dump().c_str());
    std::printf("\n");
  }
  for (const auto& e : c["sensitivity"])
    std::printf("  sensitivity  %-32s main effect %.3g in log(1+J), length scale %.3g of its range\n",
                e["factor"].get<std::string>().c_str(), e["main_effect_log1p_J"].get<double>(),
                e["length_scale_unit_box"].get<double>());
  std::printf("  -> %s/calibration.json, %s/model_order.png, %s/objective_trace.png\n", a.out.c_str(), dir.c_str(),
              dir.c_str());
  return g_stop.load() ? 130 : 0;
}

int calibrate_main(const CalibrateArgs& a) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_calibrate_signal);
  return sweep::run_world(&g_stop, [&](const sweep::World& w) { return coordinate(w, a); });
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Calibrate a plan's factors against a target (docs/calibration.md)");
  cmd->add_option("plan", a->plan, "Sweep plan (TOML) whose factors are ranges and whose design is the start")->required();
  cmd->add_option("--target", a->target, "Lab folder, measure JSON or FILE.json#section (default: the plan's measure.target)");
  cmd->add_option("--budget", a->budget, "Runs to spend, every seed counted")->required();
  cmd->add_option("--out,-o", a->out, "Calibration directory (a sweep directory; run again to resume)")->required();
  cmd->add_option("--workers,-j", a->workers, "Runs at once on this machine (default: the cores)");
  cmd->add_option("--seed", a->seed, "Seed of the search's own draws");
  cmd->add_option("--replicates", a->replicates,
                  "Seeds run at the first design point for the seed-to-seed spread (default 4; 1 = none)");
  cmd->add_flag("--quiet,-q", a->quiet, "No progress line");
  cmd->callback([a] {
    const int rc = calibrate_main(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace millsim::apps
