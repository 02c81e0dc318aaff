// millsim sweep-report DIR [--out REPORT_DIR]
#include <cstdio>

#include "commands.hpp"
#include "sweep/report.hpp"

namespace millsim::apps {

void add_sweep_report_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("sweep-report", "A sweep's runs as CSV and PNG figures (docs/sweep-format.md)");
  cmd->add_option("dir", *dir, "Sweep directory (holds catalogue.sqlite)")->required();
  cmd->add_option("--out,-o", *out, "Report folder (default DIR/report)");
  cmd->callback([dir, out] {
    const std::string o = out->empty() ? *dir + "/report" : *out;
    const sweep::ReportSummary s = sweep::write_report(*dir, o);
    std::printf("millsim sweep-report: %d runs (%d done, %d failed) -> %s, %s, %d figures in %s\n", s.runs, s.done,
                s.failed, s.runs_csv.c_str(), s.points_csv.c_str(), s.figures, o.c_str());
  });
}

}  // namespace millsim::apps
