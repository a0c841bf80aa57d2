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
      "per agent (per incarnation); every planned fault has a fault event. Prints each violation, the\n"
      "samples the processes rejected at ingress (by topic, writer and reason; docs/SECURITY.md), and\n"
      "what the database lacks (docs/RECORDING.md, \"Incomplete and damaged databases\").\n"
      "Exit code: 0 none, 1 violations or an incomplete run (no end-of-run marker: the steps recorded\n"
      "are checked, the rest cannot be), 2 no such run or one that cannot be judged (damaged, truncated,\n"
      "a newer schema, rows that do not parse).");
  cmd->add_option("run", o->run, "a run folder (runs/...) or its run.db")->required();
  cmd->add_option("--max-per-kind", o->max_per_kind, "print at most this many violations of each kind (0: all)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print {violations, by_kind, list} as one JSON object");
  cmd->callback([o, &exit_code] {
    exit_code = guarded(
        [&] {
          const check::Judgement j = check::judge_run(o->run);
          const auto& v = j.violations;
          if (o->json) {
            std::cout << check::to_json(j).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
          } else {
            for (const auto& p : j.integrity.problems) std::cout << "database: " << p << "\n";
            std::map<std::string, std::size_t> shown;
            for (const auto& x : v)
              if (o->max_per_kind == 0 || shown[x.kind]++ < o->max_per_kind)
                std::cout << x.kind << ": " << x.message << "\n";
            for (const auto& [kind, n] : shown)
              if (o->max_per_kind != 0 && n > o->max_per_kind)
                std::cout << kind << ": ... and " << (n - o->max_per_kind) << " more\n";
            if (!j.rejected.empty()) {
              // Samples the processes' ingress checks dropped (docs/SECURITY.md): not violations of
              // the run's invariants, but samples that never reached it.
              std::uint64_t total = 0;
              for (const auto& r : j.rejected) total += r.count;
              std::cout << "rejected samples: " << total << "\n";
              for (const auto& r : j.rejected)
                std::cout << "  " << r.count << " " << r.topic << " by "
                          << nlohmann::json(r.writer).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                          << ": " << r.reason << " (rejected by " << r.process << ")\n";
            }
            std::cout << (v.empty() ? "no invariant violations" : std::to_string(v.size()) + " invariant violations")
                      << (j.integrity.finished
                              ? ""
                              : " in the steps recorded; the run is incomplete, the rest was not checked")
                      << std::endl;
          }
          return v.empty() && j.integrity.finished ? runtime::kExitOk : runtime::kExitFailure;
        },
        o->json);
  });
}

}  // namespace swarm::cli
