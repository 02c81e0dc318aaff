// Temporary: replaced as the commands land.
#include "commands.hpp"
namespace millsim::apps {
void add_run_command(CLI::App&) {}
void add_bench_command(CLI::App&) {}
}  // namespace millsim::apps
