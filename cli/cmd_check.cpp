#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "swarm/check/check.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {

void add_check(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string run;
    bool json = false;
    std::size_t max_per_kind = 50;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check the invariants of a recorded run: never an agent in two groups at once; never a group below\n"
      "its N_min without an event saying why; no reading delivered before it was taken; steps monotonic\n"
      "per agent (per incarnation); every planned fault has a fault event. Prints each violation.\n"
      "Exit code: 0 none, 1 violations, 2 no such run.");
  cmd->add_option("run", o->run, "a run folder (runs/...) or its run.db")->required();
  cmd->add_option("--max-per-kind", o->max_per_kind, "print at most this many violations of each kind (0: all)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print {violations, by_kind, list} as one JSON object");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      const auto v = check::check_run(o->run);
      if (o->json) {
        std::cout << check::to_json(v).dump(2) << std::endl;
      } else {
        std::map<std::string, std::size_t> shown;
        for (const auto& x : v)
          if (o->max_per_kind == 0 || shown[x.kind]++ < o->max_per_kind)
            std::cout << x.kind << ": " << x.message << "\n";
        for (const auto& [kind, n] : shown)
          if (o->max_per_kind != 0 && n > o->max_per_kind)
            std::cout << kind << ": ... and " << (n - o->max_per_kind) << " more\n";
        std::cout << (v.empty() ? "no invariant violations" : std::to_string(v.size()) + " invariant violations") << std::endl;
      }
      return v.empty() ? runtime::kExitOk : runtime::kExitFailure;
    });
  });
}

}  // namespace swarm::cli
