#include <cstdio>

#include "commands.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {

// Placeholder registration (being implemented in this session): refuses with exit code 2.
void add_sweep(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("sweep", "(not available yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    std::fprintf(stderr, "error: swarm sweep is not available in this build\n");
    exit_code = runtime::kExitUsage;
  });
}

}  // namespace swarm::cli
