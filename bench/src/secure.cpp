// (g) secure mode (docs/SECURITY.md): the round trip and the start-up, plain and secure.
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

void secure_bench(const Bench& b, json& result) {
  const bool quick = b.opts().quick;
  // (g) secure mode (docs/SECURITY.md): the round trip of (a) and the start-up of (e), plain and
  // secure, measured one after the other (with --quick only when asked for by --only secure, so that
  // a quick bench of everything stays short).
  if (b.want("secure") && (!quick || b.opts().only.count("secure") > 0)) {
    json sec = json::object();
    const int samples = quick ? 300 : 3000, warmup = quick ? 30 : 200;
    json rt = json::object();
    for (const bool secure : {false, true}) {
      const std::string mode = secure ? "secure" : "plain";
      b.say("pose -> reading round trip through swarm-field-service, " + mode + " ...");
      const RoundTrips r = b.field_service_round_trips("secure-roundtrip-" + mode, 0.0, samples, warmup, secure);
      rt[mode] = {{"median", quantile(r.rtt_us, 0.5)},
                  {"p99", quantile(r.rtt_us, 0.99)},
                  {"samples", r.rtt_us.size()},
                  {"lost", r.lost}};
    }
    // What the payload's protection costs: secure mode with the samples signed only, or neither
    // signed nor encrypted (discovery still encrypted, access control still on).
    for (const auto& [mode, data] : {std::pair{"secure_sign", security::DataProtection::sign},
                                     std::pair{"secure_none", security::DataProtection::none}}) {
      b.say(std::string("pose -> reading round trip through swarm-field-service, ") + mode + " ...");
      const RoundTrips r =
          b.field_service_round_trips(std::string("secure-roundtrip-") + mode, 0.0, samples, warmup, true, data);
      rt[mode] = {{"median", quantile(r.rtt_us, 0.5)},
                  {"p99", quantile(r.rtt_us, 0.99)},
                  {"samples", r.rtt_us.size()},
                  {"lost", r.lost}};
    }
    rt["ratio_median"] = ratio(rt["secure"]["median"].get<double>(), rt["plain"]["median"].get<double>());
    rt["ratio_p99"] = ratio(rt["secure"]["p99"].get<double>(), rt["plain"]["p99"].get<double>());
    sec["roundtrip_us"] = rt;
    json st = json::object();
    for (const int n : quick ? std::vector<int>{3} : std::vector<int>{16, 48}) {
      json row = json::object();
      for (const bool secure : {false, true}) {
        if (runtime::stop_requested()) break;
        const std::string mode = secure ? "secure" : "plain";
        b.say("swarm run: " + std::to_string(n) + " agents, lock-step, " + mode + " ...");
        const std::string name = "secure-startup-" + std::to_string(n) + "-" + mode;
        const auto out = b.run(b.scenario(name, n, Bench::kLockstepClock, 100, 0.0), name, std::nullopt, secure);
        const json& s = out.summary;
        row[mode] = {{"ready_s", s["startup"]["all_agents_ready_s"]},
                     {"wall_time_s", s["wall_time_s"]},
                     {"steps_per_s", lockstep_rate(b.dir() / name)},
                     {"steps", s["steps"]},
                     {"credentials_s", s["security"].value("credentials_s", json(nullptr))},
                     {"rss_mb", s["startup"]["rss_mb_per_agent_median"]},
                     {"process_failures", s["process_failures"].size()}};
      }
      const auto r = [&](const char* key) {
        return row.contains("secure") && row["secure"][key].is_number() && row["plain"][key].is_number()
                   ? ratio(row["secure"][key].get<double>(), row["plain"][key].get<double>())
                   : json(nullptr);
      };
      row["ratio_ready"] = r("ready_s");
      row["ratio_steps_per_s"] = r("steps_per_s");
      st[std::to_string(n)] = row;
    }
    sec["startup"] = st;
    result["secure"] = sec;
  }
}

}  // namespace swarm::bench
