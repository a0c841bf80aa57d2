#pragma once
// `swarm analyze`: the thesis's analysis formulas from the command line.
//   swarm analyze explorability --sigma S --epsilon E --step D --gradient G [--p P] [--json]
//   swarm analyze nmin --sigma S (--delta DZ | --step D --gradient G) --p P --epsilon E --m M
//                      [--variant thesis|exact] [--dims 2|3] [--radius A] [--curvature] [--json]
//   swarm analyze hinf --agents N --radius A --q Q --w W --v V [--gamma G] [--json]
//   swarm analyze kalman --agents N --radius A --sigma-v S2 --sigma-w S3 [--json]
// Human-readable text by default; exactly one JSON object on stdout with --json. Bad arguments
// print an error naming the flag on stderr and set exit_code = 2 (0 otherwise).
#include <CLI/CLI.hpp>

namespace swarm::analyze {

// Adds the `analyze` subcommand (and its four subcommands) to `parent`. `exit_code` must outlive
// parent.parse(); the callbacks write the result code into it.
void register_commands(CLI::App& parent, int& exit_code);

}  // namespace swarm::analyze
