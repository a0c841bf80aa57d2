#include "commands.hpp"
#include "swarm/analyze/analyze.hpp"

namespace swarm::cli {
void add_analyze(CLI::App& app, int& exit_code) { swarm::analyze::register_commands(app, exit_code); }
}  // namespace swarm::cli
