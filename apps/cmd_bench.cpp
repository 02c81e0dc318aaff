// millsim bench: particle-timesteps per second of wall time with the drive on,
// for lab-2d, lab-3d, and lab-3d lengthened to about 500 ... 20,000 balls, with
// the share of each stage of the step, on each of the thread counts asked for.
#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "dynamics/initial_state.hpp"
#include "dynamics/step.hpp"
#include "geometry/lifter_mill.hpp"
#include "geometry/stl_writer.hpp"
#include "io/atomic_text.hpp"
#include "scene/load_scene.hpp"

namespace millsim::apps {
namespace {

struct BenchArgs {
  std::string scenes = std::string(MILLSIM_SOURCE_DIR) + "/scenes";
  std::vector<int> balls = {500, 1500, 5000, 20000};
  double settle = 1.0, warm = 0.3;
  long steps = 2000;
  std::vector<int> threads = {1};
  bool bullet = true, lab = true, fan_walls = false;
  std::string json;
};

struct Figure {
  std::string name;
  int bodies;
  long steps;
  double wall, rate;
  StageTimes times;
  double bytes_per_body;  // heap the state and workspace hold, after settling, per body
  int threads;
  double steps_per_build;  // timed steps per neighbour-list build (0: the backend keeps none)
};

// Bytes malloc has handed out and not taken back (small blocks and mmapped ones).
double heap_in_use() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks) + static_cast<double>(mi.hblkhd);
}

// Settles (untimed) with the drive already at speed, then times `steps` steps.
Figure measure(const std::string& name, MillModel m, const BenchArgs& a) {
  m.drive.ramp_time = 0;
  const double heap0 = heap_in_use();
  MillState s = initial_state(m);
  Workspace ws(m);
  s.time = -a.settle;
  const std::int64_t settle_steps = std::llround(a.settle / m.dt);
  m.settle_time = settle_steps * m.dt;
  s.time = -m.settle_time;
  while (s.step < settle_steps + std::llround(a.warm / m.dt)) step(m, s, ws);
  // The detector's mesh BVH and the Bullet world's copy of it are counted too: per body
  // they vanish as the charge grows.
  const double per_body = (heap_in_use() - heap0) / m.body_count();
  ws.times = StageTimes{};
  const std::uint64_t builds0 = ws.detector->list_builds();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < a.steps; ++k) step(m, s, ws);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::uint64_t builds = ws.detector->list_builds() - builds0;
  Figure f{name, m.body_count(), a.steps, wall, a.steps * static_cast<double>(m.body_count()) / wall, ws.times,
           per_body, m.threads, builds > 0 ? static_cast<double>(a.steps) / builds : 0.0};
  const double sum = f.times.detect + f.times.forces + f.times.integrate + f.times.account;
  std::printf("%-22s %6d bodies %2d thr  %9.3g particle-steps/s  %7.3f us/particle-step  "
              "detect %4.1f%%  forces %4.1f%%  integrate %4.1f%%  books %4.1f%%  %5.0f B/body  list every %.0f steps\n",
              name.c_str(), f.bodies, f.threads, f.rate, 1e6 / f.rate, 100 * f.times.detect / sum,
              100 * f.times.forces / sum, 100 * f.times.integrate / sum, 100 * f.times.account / sum, f.bytes_per_body,
              f.steps_per_build);
  std::fflush(stdout);
  return f;
}

// lab-3d with the mill lengthened so that ~n balls keep the 30 % fill; its meshes
// are written by the project's generator to a temporary folder.
MillModel longer_lab3d(const std::string& scene, int n, bool fan_walls) {
  const double length = 0.3048 * n / 1475.0;
  LifterMillParams p;
  p.length = length;
  p.fan_walls = fan_walls;
  const MillParts parts = make_lifter_mill(p);
  const auto dir = std::filesystem::temp_directory_path() / ("millsim-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_stl(parts.shell, (dir / "shell.stl").string(), "shell");
  write_stl(parts.back, (dir / "back.stl").string(), "back");
  write_stl(parts.front, (dir / "front.stl").string(), "front");
  MillModel m = load_scene(scene, {"mill.length=" + std::to_string(length), "charge.placement=\"lattice\"",
                                   "mill.parts.0.mesh=\"" + (dir / "shell.stl").string() + "\"",
                                   "mill.parts.1.mesh=\"" + (dir / "back.stl").string() + "\"",
                                   "mill.parts.2.mesh=\"" + (dir / "front.stl").string() + "\""});
  std::filesystem::remove_all(dir);
  return m;
}

int bench(const BenchArgs& a) {
  std::printf("millsim bench: %ld timed steps each after %.2f s of settling with the drive on\n", a.steps, a.settle);
  std::vector<Figure> figs;
  auto measure_all = [&](const std::string& name, MillModel m) {
    for (int t : a.threads) {
      m.threads = t;
      figs.push_back(measure(name, m, a));
    }
  };
  if (a.lab) {
    measure_all("lab-2d", load_scene(a.scenes + "/lab-2d.toml"));
    measure_all("lab-3d", load_scene(a.scenes + "/lab-3d.toml"));
  }
  if (a.bullet && a.lab) {  // the same scene through Bullet's generic pipeline, as a baseline in the same run
    measure_all("lab-2d (bullet)", load_scene(a.scenes + "/lab-2d.toml", {"simulation.collision=\"bullet\""}));
    measure_all("lab-3d (bullet)", load_scene(a.scenes + "/lab-3d.toml", {"simulation.collision=\"bullet\""}));
  }
  for (int n : a.balls)
    measure_all("lab-3d x" + std::to_string(n) + (a.fan_walls ? " fan" : ""),
                longer_lab3d(a.scenes + "/lab-3d.toml", n, a.fan_walls));
  if (!a.json.empty()) {
    std::ostringstream out;
    out << "[\n";
    for (std::size_t i = 0; i < figs.size(); ++i) {
      const Figure& f = figs[i];
      out << "  {\"name\": \"" << f.name << "\", \"bodies\": " << f.bodies << ", \"steps\": " << f.steps
          << ", \"wall_s\": " << f.wall << ", \"particle_steps_per_s\": " << f.rate << ", \"detect_s\": "
          << f.times.detect << ", \"forces_s\": " << f.times.forces << ", \"integrate_s\": " << f.times.integrate
          << ", \"books_s\": " << f.times.account << ", \"bytes_per_body\": " << f.bytes_per_body << ", \"threads\": " << f.threads
          << ", \"steps_per_list_build\": " << f.steps_per_build << "}" << (i + 1 < figs.size() ? "," : "") << "\n";
    }
    out << "]\n";
    io::write_text_atomically(a.json, out.str());
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure particle-timesteps per second (drive on) and the stage profile");
  cmd->add_option("--scenes", a->scenes, "Folder with lab-2d.toml and lab-3d.toml");
  cmd->add_option("--steps", a->steps, "Timed steps per case");
  cmd->add_option("--balls", a->balls, "Ball counts for the scaling cases (lab-3d lengthened)");
  cmd->add_option("--settle", a->settle, "Untimed settling before timing [s]");
  cmd->add_option("--json", a->json, "Also write the figures as JSON");
  cmd->add_flag("!--no-bullet", a->bullet, "Skip the Bullet-backend baselines");
  cmd->add_flag("!--no-lab", a->lab, "Skip lab-2d and lab-3d themselves (only the --balls cases)");
  cmd->add_option("--threads", a->threads, "Thread counts to measure each case with (simulation.threads)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--fan-walls", a->fan_walls, "End walls of the --balls cases as fans from the axis (CAD style)");
  cmd->callback([a] { bench(*a); });
}

}  // namespace millsim::apps
