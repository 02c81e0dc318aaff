// millsim run SCENE --out RUN.h5 [--duration S] [--seed N] [--set key=value ...] [--restart OLD.h5]
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include <toml++/toml.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "dynamics/energy.hpp"
#include "dynamics/initial_state.hpp"
#include "io/run_writer.hpp"
#include "io/xdmf_writer.hpp"
#include "output_path.hpp"
#include "run_estimate.hpp"
#include "progress.hpp"
#include "scene/load_scene.hpp"
#include "scene/start_file.hpp"

namespace millsim::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct RunArgs {
  std::string scene, out;
  // Kept as typed: they go through the scene's own validation as overrides.
  std::string duration, seed;
  std::vector<std::string> sets;
  std::string restart;
  std::string bullet_world;  // also write the final Bullet world here (.bullet)
  bool quiet = false;
  bool force = false;
};

// The scene's mesh files, as load_scene resolves them, so that -o cannot name one.
std::vector<std::string> mesh_files(const MillModel& m, const std::string& scene) {
  std::vector<std::string> files;
  try {
    const toml::table root = toml::parse(m.resolved_scene);
    const auto base = std::filesystem::path(scene).parent_path();
    if (const toml::array* parts = root["mill"]["parts"].as_array())
      for (const auto& p : *parts)
        if (const auto* t = p.as_table())
          if (const auto mesh = (*t)["mesh"].value<std::string>())
            files.push_back(std::filesystem::path(*mesh).is_absolute() ? *mesh : (base / *mesh).string());
  } catch (const std::exception&) {
    // load_scene already accepted this text; an unreadable copy only loses the mesh check.
  }
  return files;
}

// --duration and --seed are refused by the scene validation as --set would be; name them as typed.
MillModel load_with_shorthands(const RunArgs& a) {
  std::vector<std::string> overrides = a.sets;
  if (!a.duration.empty()) overrides.push_back("simulation.duration=" + a.duration);
  if (!a.seed.empty()) overrides.push_back("simulation.seed=" + a.seed);
  try {
    return load_scene(a.scene, overrides);
  } catch (const InputError& e) {
    std::string msg = e.what();
    for (const auto& [key, option, value] : {std::tuple{"simulation.duration", "--duration", a.duration},
                                             std::tuple{"simulation.seed", "--seed", a.seed}}) {
      const std::string from = std::string("--set ") + key + ":";
      if (!value.empty() && msg.rfind(from, 0) == 0)
        msg = std::string(option) + " " + value + ":" + msg.substr(from.size());
    }
    throw InputError(msg);
  }
}

int run(const RunArgs& a) {
  // Installed before any file is opened, so no signal can end the process with a temporary left.
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(sig, on_signal);
  const MillModel m = [&] {
    MillModel loaded = load_with_shorthands(a);
    if (a.restart.empty()) return loaded;
    const RunStart r = restart_from(a.restart, loaded);
    // The drive is a function of time from t = 0, so the mill's pose is not carried over.
    if (!a.quiet)
      std::fprintf(stderr, "millsim run: bodies from %s at t = %.4g s; the mill angle restarts at 0 (it was %.4g rad)\n",
                   a.restart.c_str(), r.time, r.mill_angle);
    return loaded;
  }();
  std::vector<std::string> inputs = mesh_files(m, a.scene);
  inputs.insert(inputs.end(), {a.scene, a.restart, m.start.empty() ? std::string() : m.start.source});
  check_output_path("--out", a.out, inputs);
  const RunEstimate est = estimate_run(m);
  if (!a.force) check_estimate(est, std::filesystem::path(a.out).parent_path().string());
  if (!a.quiet) std::fprintf(stderr, "millsim run: %s\n", est.line().c_str());

  MillState s;
  try {
    s = initial_state(m);
  } catch (const InputError& e) {
    // A start file's errors begin with that file; the others name a scene key.
    const std::string msg = e.what();
    const bool own_file = !m.start.empty() && msg.rfind(m.start.source + ":", 0) == 0;
    throw InputError(own_file ? msg : a.scene + ": " + msg);
  }
  Workspace ws(m);
  io::RunWriter writer(a.out, m);
  ProgressReporter bar("millsim run");
  RunControl ctl;
  ctl.stop = &g_stop;
  if (!a.quiet) ctl.progress = [&](const Progress& p) { bar.update(p); };
  const RunResult r = run_simulation(m, s, ws, &writer, ctl);
  if (!a.quiet) bar.done();
  if (r.interrupted || g_stop.load()) {
    writer.abandon();
    std::fprintf(stderr, "millsim run: interrupted at t = %.3f s; no output written\n", s.time);
    return 130;
  }
  if (!r.failed.empty()) {
    writer.abandon();
    throw InputError(a.scene + ": " + r.failed + "; no output written");
  }
  writer.finish(m, s, r);
  if (!a.bullet_world.empty()) ws.world->serialize(a.bullet_world);
  const std::string xmf = io::default_xdmf_path(a.out);
  try {
    // Capped so a long run's .xmf stays small; export-xdmf --every 1 writes every sample.
    io::write_xdmf(a.out, xmf, io::xdmf_every_for(a.out, 2000));
  } catch (const std::exception& e) {
    throw InputError(std::string(e.what()) + " (the run file " + a.out + " is complete)");
  }

  const EnergyLedger& e = s.energy;
  const double ek = kinetic_translational(m, s) + kinetic_rotational(m, s);
  const double ep = potential(m, s);
  double charge_mass = 0;
  for (const auto& b : m.bodies) charge_mass += b.mass;
  std::printf("millsim run: %s -> %s\n", a.scene.c_str(), a.out.c_str());
  std::printf("  bodies          %d (%d charge), %zu mesh parts, collision %s\n", m.body_count(), m.charge_count,
              m.parts.size(), m.backend == CollisionBackend::Analytic ? "analytic" : "bullet");
  std::printf("  time step       %.4g s (t_c = %.4g s, t_c/dt = %.1f)\n", m.dt, m.contact_time, m.contact_time / m.dt);
  std::printf("  steps           %lld (settling %.3g s, driven %.3g s at %.4g rad/s)\n",
              static_cast<long long>(s.step), m.settle_time, m.duration, m.drive.omega);
  if (r.measured && m.duration > m.measure_from) {
    const double w = m.duration - m.measure_from, p = (e.work_in - r.work_in_at_measure) / w;
    std::printf("  mean power      %.4g W (%.4g W/kg of charge) over the window %.3g..%.3g s (%.3g revolutions)\n", p,
                p / charge_mass, m.measure_from, m.duration, w * m.drive.omega / (2 * M_PI));
  } else if (m.duration > 0) {
    std::printf("  mean power      none: the run ends at %.3g s, before its measurement window opens at %.3g s"
                " (measure.from); %.4g W over the whole driven phase, spin-up included\n",
                m.duration, m.measure_from, e.work_in / m.duration);
  }
  std::printf("  energy at end   kinetic %.4g J, potential %.4g J, elastic %.4g J\n", ek, ep, e.elastic());
  std::printf("  containment     %d bodies outside the mill at worst; largest overlap %.3g of a radius\n",
              r.max_escaped, r.max_overlap);
  std::printf("  books           %.4g J dissipated (normal %.4g, tangential %.4g, rolling %.4g), torque model %.4g J,"
              " integrator %.4g J (%.2g of the work)\n", e.dissipated(), e.diss_n, e.diss_t, e.diss_r, e.diss_torque,
              e.integrator(), e.work_in > 0 ? e.integrator() / e.work_in : 0.0);
  std::printf("  wall time       %.2f s, %.3g particle-steps/s, sim/wall %.3g\n", r.wall,
              r.wall > 0 ? static_cast<double>(r.steps) * m.body_count() / r.wall : 0.0,
              r.wall > 0 ? (m.settle_time + m.duration) / r.wall : 0.0);
  if (r.driven_wall > 0)
    std::printf("  driven phase    %.2f s wall for %lld steps, %.3g particle-steps/s\n", r.driven_wall,
                static_cast<long long>(r.driven_steps), static_cast<double>(r.driven_steps) * m.body_count() / r.driven_wall);
  const double err = balance_error(m, s);
  std::printf("  energy balance  work_in - (dE + books + integrator) = %.4g J (%.3g %% of work_in)\n", err,
              e.work_in != 0 ? 100 * err / e.work_in : 0.0);
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scene and write the run to HDF5");
  cmd->add_option("scene", args->scene, "Scene file (TOML), e.g. scenes/lab-3d.toml")->required();
  cmd->add_option("--out,-o", args->out, "Output HDF5 file; written as OUT.tmp-PID and renamed when complete")
      ->required();
  cmd->add_option("--duration", args->duration, "Simulated time after settling [s] (simulation.duration)");
  cmd->add_option("--seed", args->seed, "Random seed (simulation.seed)");
  cmd->add_option("--set", args->sets, "Override any scene key: --set contact.alpha=0.5 (repeatable)");
  cmd->add_option("--restart", args->restart,
                  "Start every body from this run file's last output sample (docs/scene-format.md, Starting from a file)");
  cmd->add_option("--bullet-world", args->bullet_world,
                  "Also write the final Bullet world (bodies, shapes, kinematic mill parts) as a .bullet file");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress output");
  cmd->add_flag("--force", args->force, "Run even when the estimate exceeds the machine's memory, disk or 30 days");
  cmd->callback([args] {
    const int rc = run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace millsim::apps
