#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "swarm/bench/bench.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::cli {

void add_bench(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<bench::BenchOptions>();
  auto json = std::make_shared<bool>(false);
  auto only = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Measure swarm beside raw Cyclone DDS on this machine, in the same run, and print a table:\n"
      "(a) pose -> reading round trip vs a raw DDS ping-pong; (b) injected-latency accuracy at 1, 5, 50 ms;\n"
      "(c) lock-step steps/s for 3, 16, 64, 128 agents; (d) wall-clock deadline misses with 128 agents at\n"
      "10 and 50 Hz; (e) start-up (every agent matched every other's pose) and RSS per agent for 16, 64,\n"
      "128, 200 processes, beside raw DDS processes doing the same; (f) group formation request -> commit\n"
      "for 48 and 128 agents; (g) secure mode beside plain: the round trip of (a) and the start-up and steps/s\n"
      "of 16- and 48-agent runs (docs/SECURITY.md); (h) pack mode (--agents-per-process): ready time, lock-step steps/s and\n"
      "RSS per agent of 128 agents at 1 and 16 per process and of 1,000 agents at 16 and 40 per process; (i) the CPU of a\n"
      "wall-clock agent while the world waits for the rest of the swarm.\n"
      "The whole bench takes several minutes; --quick runs a small subset (CI).\n"
      "Every run's folder is kept under --out. Exit code: 0 done, 1 a benchmark could not run, 130 interrupted.");
  cmd->add_flag(
      "--quick", opts->quick,
      "a small subset in about a minute: (a), (b) at 1 ms, (c)/(e) with 3 and 16 agents, (d) with 8, (h) 16 agents 8 per process, (i) over 2 s");
  cmd->add_flag("--json", *json, "print exactly one JSON object on stdout (progress goes to stderr)");
  cmd->add_option("--out", opts->out_dir, "folder of the bench's runs (default: runs/bench-<date>-<time>)");
  cmd->add_option(
         "--only", *only,
         "run only these (repeatable): roundtrip, latency, lockstep, wallclock, startup, formation, secure, pack, idle")
      ->check(CLI::IsMember(
          {"roundtrip", "latency", "lockstep", "wallclock", "startup", "formation", "secure", "pack", "idle"}));
  cmd->callback([opts, json, only, &exit_code] {
    exit_code = guarded([&] {
      opts->only = std::set<std::string>(only->begin(), only->end());
      std::FILE* progress = *json ? stderr : stdout;
      opts->progress = [progress](const std::string& s) {
        std::fprintf(progress, "%s\n", s.c_str());
        std::fflush(progress);
      };
      const nlohmann::json r = bench::run_bench(*opts);
      if (*json)
        std::cout << r.dump(2) << std::endl;
      else
        std::cout << "\n" << bench::format_bench(r) << std::flush;
      return runtime::stop_requested() ? runtime::kExitInterrupted : runtime::kExitOk;
    });
  });
}

}  // namespace swarm::cli
