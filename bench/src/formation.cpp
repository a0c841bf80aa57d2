// (f) group formation: request -> committed, by coordinator/tools/formation_bench.py.
#include "harness.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "stats.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::bench {
namespace fs = std::filesystem;
using nlohmann::json;

void formation_bench(const Bench& b, json& result) {
  const bool quick = b.opts().quick;
  // (f) group formation: coordinator/tools/formation_bench.py (request -> committed).
  if (b.want("formation") && !quick) {
    json form = json::object();
    for (const int n : {48, 128}) {
      if (runtime::stop_requested()) break;
      b.say("group formation: " + std::to_string(n) + " agents (coordinator/tools/formation_bench.py) ...");
      const fs::path out = b.dir() / ("formation-" + std::to_string(n));
      fs::create_directories(out);
      const std::string log = (out / "formation_bench.out").string();
      const std::string cmd = "SWARM_BIN='" + b.bin() + "' python3 '" +
                              runtime::share_path("coordinator/tools/formation_bench.py") + "' " + std::to_string(n) +
                              " 5 '" + out.string() + "' > '" + log + "' 2>&1";
      const int rc = std::system(cmd.c_str());
      const json r = last_json_line(log);
      if (!r.is_object()) {
        form[std::to_string(n)] = {{"error", "formation_bench.py exited with " + std::to_string(rc) + "; see " + log}};
        continue;
      }
      form[std::to_string(n)] = {{"agents", n},
                                 {"request_to_commit_ms", {{"p50", r["latency_ms_p50"]}, {"p99", r["latency_ms_p99"]}}},
                                 {"requests", r["requests"]},
                                 {"results", r["results"]},
                                 {"ready_s", r["all_ready_s"]}};
    }
    result["formation"] = form;
  }
}

}  // namespace swarm::bench
