// millsim: command-line front end over the millsim_core library.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "memory_policy.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  millsim::apps::set_memory_policy();
  CLI::App app{"millsim: DEM simulator of tumbling (ball) mills"};
  app.require_subcommand(1);
  app.set_version_flag("--version", MILLSIM_VERSION);
  millsim::apps::add_run_command(app);
  millsim::apps::add_bench_command(app);
  millsim::apps::add_mill_mesh_command(app);
  millsim::apps::add_measure_command(app);
  millsim::apps::add_compare_command(app);
  millsim::apps::add_export_lab_command(app);
  millsim::apps::add_export_xdmf_command(app);
  millsim::apps::add_track_command(app);
  millsim::apps::add_render_command(app);
  millsim::apps::add_track_validate_command(app);
  millsim::apps::add_sweep_command(app);
  millsim::apps::add_sweep_report_command(app);
  millsim::apps::add_calibrate_command(app);
  millsim::apps::add_diagnose_command(app);
  millsim::apps::add_compare_configs_command(app);
  millsim::apps::add_diagnose_blind_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const millsim::InputError& e) {
    std::fprintf(stderr, "millsim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "millsim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
