// Temporary: replaced as the commands land.
#include "commands.hpp"
namespace millsim::apps {
void add_bench_command(CLI::App&) {}
}  // namespace millsim::apps
