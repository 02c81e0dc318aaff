// millsim export-xdmf RUN.h5 [--out RUN.xmf] [--every K]: an XDMF file that lets ParaView open
// the run's bodies and mill parts over time without copying data
// (docs/output-format.md, Opening a run in ParaView).
#include <cstdio>

#include "commands.hpp"
#include "output_path.hpp"
#include "io/xdmf_writer.hpp"

namespace millsim::apps {

void add_export_xdmf_command(CLI::App& app) {
  struct Args {
    std::string run, out;
    std::size_t every = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export-xdmf", "Write an XDMF file (for ParaView) pointing into a run file");
  cmd->add_option("run", a->run, "Run file (RUN.h5)")->required();
  cmd->add_option("--out", a->out, "XDMF file to write (default: RUN.xmf beside the run file)");
  cmd->add_option("--every", a->every, "One frame per K charge samples (default 1: all)")->check(CLI::PositiveNumber);
  cmd->callback([a] {
    const std::string out = a->out.empty() ? io::default_xdmf_path(a->run) : a->out;
    check_output_path("--out", out, {a->run});
    io::write_xdmf(a->run, out, a->every);
    std::printf("millsim export-xdmf: %s -> %s\n", a->run.c_str(), out.c_str());
  });
}

}  // namespace millsim::apps
