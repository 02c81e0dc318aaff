#pragma once
// Each sub-command registers itself on the CLI11 app; main() only dispatches.
#include <CLI/CLI.hpp>

namespace millsim::apps {
void add_run_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_mill_mesh_command(CLI::App& app);
void add_measure_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_export_lab_command(CLI::App& app);
void add_export_xdmf_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_track_validate_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_sweep_report_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_diagnose_command(CLI::App& app);
void add_compare_configs_command(CLI::App& app);
void add_diagnose_blind_command(CLI::App& app);
}  // namespace millsim::apps
