#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "swarm/bench/bench.hpp"
#include "swarm/bench/scaling.hpp"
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
      "--scaling runs instead a scaling curve: the start-up of swarms of growing size (default 8 to 200 processes,\n"
      "and 100 to 1,000 agents 16 per process), raw DDS beside each unpacked size, with ready time, CPU seconds,\n"
      "UDP datagrams and RSS per agent against the number of agents, in OUT/scaling.csv and OUT/scaling.png\n"
      "(about 15-30 minutes on 2 cores; with --quick: 4 and 8 processes and 32 agents packed, under a minute).\n"
      "Every run's folder is kept under --out. Exit code: 0 done, 1 a benchmark could not run, 130 interrupted.");
  cmd->add_flag(
      "--quick", opts->quick,
      "a small subset in about a minute: (a), (b) at 1 ms, (c)/(e) with 3 and 16 agents, (d) with 8, (h) 16 agents 8 per process, (i) over 2 s, (j) 1,000 agents");
  cmd->add_flag("!--no-poll-idle", opts->poll_idle,
                "measure (a) and (b) with the processors' idle states as they are (by default the bench holds\n"
                "/dev/cpu_dma_latency at 0 while they run, so that an idle core polls instead of halting: needs root;\n"
                "without it the JSON's cpu_idle says so and the figures carry the wake-up of a halted core)");
  cmd->add_flag("--json", *json, "print exactly one JSON object on stdout (progress goes to stderr)");
  cmd->add_option("--out", opts->out_dir, "folder of the bench's runs (default: runs/bench-<date>-<time>)");
  cmd->add_option(
         "--only", *only,
         "run only these (repeatable): roundtrip, latency, lockstep, wallclock, startup, formation, secure, pack, idle, "
         "sweep")
      ->check(CLI::IsMember({"roundtrip", "latency", "lockstep", "wallclock", "startup", "formation", "secure", "pack",
                             "idle", "sweep"}));
  CLI::Option* scaling = cmd->add_flag(
      "--scaling", opts->scaling,
      "the scaling curve (alone, unless --only names other benchmarks too): for each size, a lock-step swarm run\n"
      "until every agent has seen every other (the start-up of (e); (h) for packed sizes) and, beside each unpacked\n"
      "size, raw DDS processes doing the same (swarm-bench-raw mesh). Per size: ready time (or how many were\n"
      "ready when it gave up), CPU seconds of the run's processes (user + system, from getrusage of the children),\n"
      "UDP datagrams sent during it (/proc/net/snmp: the whole network namespace, so anything else sending on\n"
      "this machine's loopback counts too) and RSS per agent (median). Writes OUT/scaling.csv and\n"
      "OUT/scaling.png, and a `scaling` object with --json");
  const auto sizes_check = [](const std::string& flag, bool packed) {
    return [flag, packed](const std::string& v) {
      try {
        bench::parse_scaling_sizes(flag, v, packed);
        return std::string();
      } catch (const std::invalid_argument& e) {
        return std::string(e.what()).substr(flag.size() + 2);  // CLI11 names the flag itself
      }
    };
  };
  auto sizes = std::make_shared<std::string>(), packed = std::make_shared<std::string>();
  cmd->add_option("--scaling-sizes", *sizes,
                  "LIST: the unpacked sizes of --scaling, process counts (one agent each) separated by commas, 2 to\n"
                  "247 (default 8,16,32,64,128,200; --quick 4,8); none: no unpacked sizes (and no raw DDS)")
      ->check(sizes_check("--scaling-sizes", false))
      ->needs(scaling);
  cmd->add_option(
         "--scaling-packed", *packed,
         "LIST: the packed sizes of --scaling, agent counts N or NxK (K agents per process, default 16),\n"
         "e.g. 100,250,1000x40; at most 247 processes (default 100,250,500,1000; --quick 32); none: no packed sizes")
      ->check(sizes_check("--scaling-packed", true))
      ->needs(scaling);
  cmd->add_option("--scaling-timeout", opts->scaling_timeout_s,
                  "S: the start timeout of each size of --scaling: a swarm run whose agents have not all appeared by\n"
                  "then steps on without the missing ones (its row says how many were ready by the end of the run);\n"
                  "raw DDS's mesh is given up on after S (default 170, --quick 60)")
      ->check(CLI::Range(1.0, 3600.0))
      ->needs(scaling);
  cmd->callback([opts, json, only, sizes, packed, &exit_code] {
    exit_code = guarded([&] {
      opts->only = std::set<std::string>(only->begin(), only->end());
      // --scaling alone runs only the curve; with --only, those benchmarks as well.
      if (opts->scaling && opts->only.empty()) opts->only = {"scaling"};
      if (!sizes->empty()) opts->scaling_sizes = bench::parse_scaling_sizes("--scaling-sizes", *sizes, false);
      if (!packed->empty()) opts->scaling_packed = bench::parse_scaling_sizes("--scaling-packed", *packed, true);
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
