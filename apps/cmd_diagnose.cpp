// millsim diagnose LAB --scene BASE.toml --out DIR [--effects EFFECTS.toml] [--library LIB] [--budget N] [--workers N]
// millsim diagnose-blind --scene BASE.toml --cases N --seed S --out DIR [...]
// Both run under `mpirun -np K` as a sweep does (docs/diagnosis.md).
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "core/error.hpp"
#include "diagnose/blind.hpp"
#include "diagnose/slow_noise.hpp"
#include "output_path.hpp"

namespace millsim::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_diagnose_signal(int) { g_stop.store(true); }

struct DiagnoseArgs {
  std::string lab, scene, out, effects, library;
  int budget = -1, workers = -1, confirm = 4, cases = 30;
  double lab_duration = 0, p_none = -1;  // diagnose-blind: the labs' simulation.duration (0 = the library's)
  std::uint64_t seed = 1;
  bool quiet = false, no_pairs = false, no_html = false, whole = false, short_reference = false;
};

// The effects file beside the scene when none is named: effects-STEM.toml.
std::string effects_path(const DiagnoseArgs& a) {
  if (!a.effects.empty()) return a.effects;
  const std::filesystem::path s(a.scene);
  const std::filesystem::path p = s.parent_path() / ("effects-" + s.stem().string() + ".toml");
  if (!std::filesystem::is_regular_file(p))
    throw InputError("--effects: not given, and " + p.string() + " (the default beside the scene) does not exist");
  return p.string();
}

void check_budget(diagnose::Library& lib, int extra, int budget, const std::string& lib_dir) {
  if (budget < 0) return;
  int done = 0;
  for (const auto& r : lib.runs()) done += r.origin == "library";
  // Long base runs already measured have left their pieces file (slow_noise.hpp).
  for (int k = 0; k < lib.effects().long_seeds; ++k)
    extra += !std::filesystem::exists(diagnose::pieces_path(lib_dir, diagnose::kLongSeed0 + k));
  const int need = std::max(0, lib.size() - done) + extra;
  if (need > budget)
    throw InputError("--budget " + std::to_string(budget) + ": the library needs " + std::to_string(lib.size() - done) +
                     " more runs (of " + std::to_string(lib.size()) + ") and this diagnosis " + std::to_string(extra) +
                     " more; raise the budget or shrink [library] in the effects file");
}

void build(diagnose::Library& lib, bool quiet) {
  if (!quiet) std::fprintf(stderr, "millsim diagnose: library %s: %d runs\n", lib.session().catalogue().path().c_str(), lib.size());
  const sweep::Counts c = lib.build();
  if (g_stop.load()) throw InputError("interrupted while building the library: run the same command again to go on");
  if (c.failed > 0 && !quiet)
    std::fprintf(stderr, "millsim diagnose: %d library runs failed (sqlite3 %s \"SELECT run, error FROM runs WHERE status = 'failed'\")\n",
                 c.failed, lib.session().catalogue().path().c_str());
}

// The library's long base runs, when its effects file asks for them (slow_noise.hpp).
diagnose::SlowNoise long_runs(const sweep::World& w, const DiagnoseArgs& a, diagnose::Library& lib, const std::string& lib_dir) {
  const double piece = diagnose::library_groups(lib.runs(), lib.effects()).window();
  diagnose::SlowNoise s = diagnose::build_slow_noise(w, a.scene, lib.effects(), {lib_dir, a.workers, false, a.quiet}, &g_stop, piece);
  if (g_stop.load()) throw InputError("interrupted while running the long base runs: run the same command again to go on");
  return s;
}

diagnose::PipelineOptions pipeline(const DiagnoseArgs& a) {
  diagnose::PipelineOptions o;
  o.confirm_seeds = a.confirm;
  o.html = !a.no_html;
  o.fit.allow_pairs = !a.no_pairs;
  o.fit.long_reference = !a.short_reference;
  o.pieces = !a.whole;
  return o;
}

int coordinate(const sweep::World& w, const DiagnoseArgs& a) {
  const std::string lib_dir = a.library.empty() ? a.out + "/library" : a.library;
  diagnose::Library lib(w, a.scene, diagnose::load_effects(effects_path(a)), {lib_dir, a.workers, false, a.quiet}, &g_stop);
  check_budget(lib, a.confirm, a.budget, lib_dir);
  build(lib, a.quiet);
  const diagnose::SlowNoise slow = long_runs(w, a, lib, lib_dir);
  const nlohmann::json r = diagnose::diagnose_lab(lib, a.lab, a.out, pipeline(a), &slow);
  lib.session().scheduler().release();
  std::printf("millsim diagnose: %s against %s: %s", a.lab.c_str(), a.scene.c_str(), r["verdict"].get<std::string>().c_str());
  if (r["verdict"] != "no gap") std::printf(" (best: %s)", r["best"].get<std::string>().c_str());
  std::printf("; %d of %zu measurands differ significantly\n", r["failing_base"].get<int>(), r["gaps"].size());
  int k = 0;
  for (const auto& m : r["ranking"]) {
    std::printf("  %2d. %-28s weight %.3f  score %8.2f  p(residual) %.2g", ++k, m["model"].get<std::string>().c_str(),
                m["weight"].get<double>(), m["score"].get<double>(), m["p_residual"].get<double>());
    if (m.contains("strengths"))
      for (const auto& s : m["strengths"])
        std::printf("  %s = %.4g [%.4g, %.4g]", s["effect"].get<std::string>().c_str(), s["value"].get<double>(),
                    s["ci95"][0].get<double>(), s["ci95"][1].get<double>());
    std::printf("\n");
    if (k == 5) break;
  }
  const auto& c = r["confirmation"];
  if (c.contains("failing_after"))
    std::printf("  confirmation with %s: failing measurands %d -> %s\n", c["model"].get<std::string>().c_str(),
                c["failing_before"].get<int>(), c["failing_after"].dump().c_str());
  std::printf("  -> %s/report.json%s\n", a.out.c_str(), a.no_html ? "" : (", " + a.out + "/report.html").c_str());
  return g_stop.load() ? 130 : 0;
}

int coordinate_blind(const sweep::World& w, const DiagnoseArgs& a) {
  const std::string lib_dir = a.library.empty() ? a.out + "/library" : a.library;
  const diagnose::EffectsFile fx = diagnose::load_effects(effects_path(a));
  diagnose::Library lib(w, a.scene, fx, {lib_dir, a.workers, false, a.quiet}, &g_stop);
  // The labs keep their run files: each is exported as a lab folder.
  // A lab record is usually longer than a library run (the lab's noise then shrinks
  // by the window ratio, docs/diagnosis.md): --lab-duration replaces the run length.
  const diagnose::EffectsFile fx_lab = a.lab_duration > 0 ? diagnose::with_run_length(fx, a.lab_duration) : fx;
  diagnose::Library labs(w, a.scene, fx_lab, {a.out + "/labs", a.workers, false, a.quiet}, &g_stop, sweep::Keep::Run);
  check_budget(lib, a.cases * (1 + a.confirm), a.budget, lib_dir);
  build(lib, a.quiet);
  const diagnose::SlowNoise slow = long_runs(w, a, lib, lib_dir);
  diagnose::BlindOptions o;
  o.cases = a.cases;
  o.seed = a.seed;
  o.p_none = a.p_none;
  o.lab_duration = a.lab_duration;
  o.pipeline = pipeline(a);
  const nlohmann::json j = diagnose::run_blind(lib, labs, a.out, o, &slow);
  lib.session().scheduler().release();
  const auto& s = j["summary"];
  auto pct = [](const nlohmann::json& v) { return v.is_null() ? std::string("-") : std::to_string(static_cast<int>(std::lround(100 * v.get<double>()))) + " %"; };
  std::printf("millsim diagnose-blind: %d cases on %s: top-1 %s, truth in top 3 %s, \"none\" right %s (%d cases), "
              "interval holds the truth %s, right diagnoses with <= 1 failing measurand after %s\n",
              s["cases"].get<int>(), a.scene.c_str(), pct(s["top1"]).c_str(), pct(s["top3"]).c_str(),
              pct(s["none_right"]).c_str(), s["none_cases"].get<int>(), pct(s["interval_holds"]).c_str(),
              pct(s["right_diagnoses_with_at_most_1_failing_after"]).c_str());
  std::printf("  effect cases beyond their weakest detectable strength: %d, top-1 %s, truth in top 3 %s\n",
              s["detectable_effect_cases"].get<int>(), pct(s["top1_detectable"]).c_str(), pct(s["top3_detectable"]).c_str());
  std::printf("  -> %s/blind.json, cases.csv, confusion.csv, confusion.png\n", a.out.c_str());
  return g_stop.load() ? 130 : 0;
}

void common(CLI::App* cmd, DiagnoseArgs& a) {
  cmd->add_option("--scene", a.scene, "Base scene (TOML)")->required();
  cmd->add_option("--out,-o", a.out, "Report folder")->required();
  cmd->add_option("--effects", a.effects, "Effects file (default: effects-STEM.toml beside the scene)");
  cmd->add_option("--library", a.library, "Library folder, shared between diagnoses of one base scene (default: OUT/library)");
  cmd->add_option("--budget", a.budget, "Most runs this command may start (library and confirmations); refused before any run");
  cmd->add_option("--workers,-j", a.workers, "Runs at once on this machine (default: the cores)");
  cmd->add_option("--confirm-seeds", a.confirm, "Fresh seeds of the best effect's confirmation (0 = none)");
  cmd->add_flag("--whole-record", a.whole,
                "Measure a long lab record whole, not in pieces as long as the library's runs (biased: docs/diagnosis.md)");
  cmd->add_flag("--short-reference", a.short_reference,
                "Set a lab in pieces against the library's base runs, not the long base runs' mean (for comparison)");
  cmd->add_flag("--no-pairs", a.no_pairs, "Do not try pairs of effects when no single one explains the gap");
  cmd->add_flag("--quiet,-q", a.quiet, "No progress line");
}

}  // namespace

void add_diagnose_command(CLI::App& app) {
  auto a = std::make_shared<DiagnoseArgs>();
  CLI::App* cmd = app.add_subcommand("diagnose", "Where a lab record departs from a model, which effect explains it, and how far (docs/diagnosis.md)");
  cmd->add_option("lab", a->lab, "Lab folder, run file, measure JSON or FILE.json#section")->required();
  common(cmd, *a);
  cmd->add_flag("--no-html", a->no_html, "report.json only");
  cmd->callback([a] {
    check_output_path("--out", a->out, {a->lab, a->scene, a->effects}, OutputKind::Folder);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_diagnose_signal);
    const int rc = sweep::run_world(&g_stop, [&](const sweep::World& w) { return coordinate(w, *a); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

void add_diagnose_blind_command(CLI::App& app) {
  auto a = std::make_shared<DiagnoseArgs>();
  a->no_html = true;
  CLI::App* cmd = app.add_subcommand("diagnose-blind", "The diagnosis checked on cases whose cause is drawn and hidden (docs/diagnosis.md)");
  common(cmd, *a);
  cmd->add_option("--cases", a->cases, "Cases to draw")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", a->seed, "Seed of the draws");
  cmd->add_option("--lab-duration", a->lab_duration, "The labs' run length, s (default: the library's)")->check(CLI::PositiveNumber);
  cmd->add_option("--p-none", a->p_none, "Chance a case has no effect (default: 1 / (effects + 1), as likely as any one effect)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("!--no-case-reports", a->no_html, "Write report.html per case (default: report.json only)");
  cmd->callback([a] {
    check_output_path("--out", a->out, {a->scene, a->effects}, OutputKind::Folder);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_diagnose_signal);
    const int rc = sweep::run_world(&g_stop, [&](const sweep::World& w) { return coordinate_blind(w, *a); });
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace millsim::apps
