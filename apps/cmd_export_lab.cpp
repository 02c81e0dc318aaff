// millsim export-lab RUN.h5 --out DIR [--body NAME] [--from S] [--gyro-range-known]: a run's virtual
// instruments and drive torque as a lab folder (docs/lab-data-format.md).
#include <cstdio>

#include "commands.hpp"
#include "output_path.hpp"
#include "lab/lab_export.hpp"
#include "measure/run_reader.hpp"

namespace millsim::apps {

void add_export_lab_command(CLI::App& app) {
  struct Args {
    std::string run, out, body;
    lab::ExportOptions opt;
    double from = -1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export-lab", "Write a run's virtual instruments as a lab-data folder");
  cmd->add_option("run", a->run, "Run file (RUN.h5)")->required();
  cmd->add_option("--out", a->out, "Folder to write (replaced when complete)")->required();
  cmd->add_option("--body", a->body, "Instrumented body (default: the first)");
  cmd->add_option("--from", a->from, "Leave out every sample before this time [s] (the settling and spin-up a lab never records)");
  cmd->add_flag("--gyro-range-known", a->opt.gyro_range_known,
                "Write the gyro's range to meta.toml (default: leave it out, as a lab that does not know it would)");
  cmd->callback([a] {
    check_output_path("--out", a->out, {a->run}, OutputKind::Folder);
    measure::BodySeries b = measure::read_run(a->run, a->body);
    if (a->from >= 0) lab::keep_from(b, a->from);
    lab::export_lab(b, a->out, a->opt);
    std::printf("millsim export-lab: %s (%s) -> %s: %zu gyro, %zu camera, %zu torque samples\n", a->run.c_str(),
                b.body.c_str(), a->out.c_str(), b.gyro.t.size(), b.track.t.size(),
                b.drive_torque ? b.drive_torque->t.size() : std::size_t{0});
  });
}

}  // namespace millsim::apps
