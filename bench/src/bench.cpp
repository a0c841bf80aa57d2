// run_bench: the families of benchmarks one after the other (harness.hpp names their files), and
// format_bench, the table a user reads.
#include "swarm/bench/bench.hpp"

#include <dds/version.h>

#include <cstdio>
#include <sstream>
#include <thread>

#include "harness.hpp"
#include "idle.hpp"

namespace swarm::bench {
using nlohmann::json;

json run_bench(const BenchOptions& options) {
  Bench b(options);
  const bool quick = options.quick;
  json result = {{"quick", quick},
                 {"machine",
                  {{"cores", std::thread::hardware_concurrency()},
                   {"cyclonedds", DDS_VERSION},
                   {"load_average_at_start", load_average()}}},
                 {"bench_dir", b.dir().string()}};
  const auto t_all = Clock::now();

  roundtrip_bench(b, result);                      // (a), (b)
  const json startup = lockstep_bench(b, result);  // (c), and (e) from the same runs
  pack_bench(b, result);                           // (h)
  startup_bench(b, startup, result);               // (e) beside raw DDS
  secure_bench(b, result);                         // (g)
  wallclock_bench(b, result);                      // (d)
  // (i) a wall-clock agent's CPU while the world waits for the rest of the swarm (idle.hpp).
  if (b.want("idle")) {
    b.say("swarm-agent waiting for the world (wall clock, 10 Hz) ...");
    const std::string sc = b.scenario("idle-wait", 2, "{mode: wallclock, rate_hz: 10}", 100000, 0.0);
    result["idle_wait"] = waiting_agent_cpu(b.bin(), b.dir().string(), sc, b.uri_for(3), quick ? 2.0 : 10.0);
  }
  formation_bench(b, result);  // (f)
  sweep_bench(b, result);      // (j)
  scaling_bench(b, result);    // --scaling
  result["machine"]["load_average_at_end"] = load_average();
  result["wall_time_s"] = since(t_all);
  return result;
}

namespace {
std::string num(const json& v, const char* fmt = "%.3g") {
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v.get<double>());
  return buf;
}
}  // namespace

std::string format_bench(const json& r) {
  std::ostringstream o;
  char line[256];
  const auto row = [&](const std::string& what, const std::string& swarm, const std::string& raw,
                       const std::string& ratio, const std::string& target) {
    std::snprintf(line, sizeof line, "%-44s %-18s %-18s %-8s ", what.c_str(), swarm.c_str(), raw.c_str(),
                  ratio.c_str());
    o << line << target << "\n";  // (the target column may hold an error message of any length)
  };
  o << "swarm bench" << (r.value("quick", false) ? " --quick" : "") << ": " << r["machine"]["cores"]
    << " cores, Cyclone DDS " << r["machine"]["cyclonedds"].get<std::string>() << ", load average "
    << num(r["machine"]["load_average_at_start"], "%.1f") << " -> " << num(r["machine"]["load_average_at_end"], "%.1f")
    << " (figures on a shared machine are noisy)\n\n";
  // (--scaling alone has only its own table, below.)
  for (const char* k : {"roundtrip_us", "latency_accuracy", "lockstep", "pack", "wallclock", "startup", "secure",
                        "idle_wait", "formation", "sweep"})
    if (r.contains(k)) {
      row("figure", "swarm", "raw DDS", "ratio", "target");
      break;
    }
  if (r.contains("roundtrip_us")) {
    const auto& s = r["roundtrip_us"];
    const auto& w = r["raw_roundtrip_us"];
    row("(a) pose->reading round trip median, us", num(s["median"], "%.1f"), num(w["median"], "%.1f"),
        num(r["ratio_median"], "%.2f"), "ratio <= 2");
    row("    p99, us", num(s["p99"], "%.1f"), num(w["p99"], "%.1f"), num(r["ratio_p99"], "%.2f"), "");
    if (r.contains("cpu_idle") && !r["cpu_idle"].value("poll", false))
      row("    (idle cores halt: " + r["cpu_idle"].value("why", std::string("?")) + ")", "", "", "", "");
    if (r.contains("ddsperf_roundtrip_us"))
      for (const auto& [mode, d] : r["ddsperf_roundtrip_us"].items()) {
        if (d.contains("error")) {
          row("    ddsperf " + mode, d["error"].get<std::string>(), "", "", "");
          continue;
        }
        const bool best = mode == "listener";
        row("    vs ddsperf " + mode + ": median / p99, us", num(s["median"], "%.1f") + " / " + num(s["p99"], "%.1f"),
            num(d["median_us"], "%.1f") + " / " + num(d["p99_us"], "%.1f"),
            best ? num(r.value("ratio_median_ddsperf", json(nullptr)), "%.2f") + " / " +
                       num(r.value("ratio_p99_ddsperf", json(nullptr)), "%.2f")
                 : "",
            best ? "<= 1.5 / <= 2" : "");
      }
  }
  if (r.contains("latency_accuracy"))
    for (const auto& [k, v] : r["latency_accuracy"].items()) {
      // raw: a pong that sleeps the latency before it answers.
      const auto raw_err = [&v = v](const char* q) {
        return num(v.value("raw_abs_error_us", json::object()).value(q, json(nullptr)), "%.0f");
      };
      row("(b) injected " + k + ": |delivered-configured| p50, us", num(v["abs_error_us"]["p50"], "%.0f"),
          raw_err("p50"), "", "");
      row("    p99, us (the world's own lateness p99)",
          num(v["abs_error_us"]["p99"], "%.0f") + " (" + num(v["field_service_timer_error_us"]["p99"], "%.0f") + ")",
          raw_err("p99"), "", "p99 < 300 us");
    }
  if (r.contains("lockstep"))
    for (const auto& [k, v] : r["lockstep"].items())
      row("(c) lock-step steps/s, " + k + " agents", num(v["steps_per_s"], "%.1f"),
          num(v.value("raw_steps_per_s", json(nullptr)), "%.1f"), num(v.value("ratio", json(nullptr)), "%.2f"),
          k == "16" ? ">= 1000" : "");
  if (r.contains("pack"))
    for (const auto& [k, v] : r["pack"].items()) {
      const std::string what = std::to_string(v["agents"].get<int>()) + " agents, " +
                               std::to_string(v["agents_per_process"].get<int>()) + " per process";
      row("(h) pack: ready_s, " + what, num(v["ready_s"], "%.2f"), "", "", v["agents"] == 1000 ? "<= 30 s" : "");
      row("    lock-step steps/s", num(v["steps_per_s"], "%.1f"), "", "", v["agents"] == 1000 ? ">= 5" : "");
      row("    rss_mb per agent (median)", num(v["rss_mb"], "%.2f"), "", "", "");
    }
  if (r.contains("wallclock"))
    for (const auto& [k, v] : r["wallclock"].items())
      row("(d) deadline misses /10k agent-steps, " + std::to_string(v["agents"].get<int>()) + " agents " + k,
          num(v["misses_per_10k"], "%.1f") + " (" + std::to_string(v["agent_steps"].get<std::uint64_t>()) + ")",
          num(v.value("raw_misses_per_10k", json(nullptr)), "%.1f"), "", k == "10hz" ? "0 at 10 Hz" : "");
  if (r.contains("startup"))
    for (const auto& [k, v] : r["startup"].items()) {
      const json raw = v.value("raw", json::object());
      row("(e) start-up ready_s, " + k + " processes", num(v["ready_s"], "%.2f"),
          raw.contains("ready_s") && raw["ready_s"].is_number()
              ? num(raw["ready_s"], "%.2f")
              : "not all in " + num(raw.value("timeout_s", json(0.0)), "%.0f") + " s",
          num(v["ratio_ready"], "%.1f"),
          k == "128"   ? "<= 10 s"
          : k == "200" ? "<= 20 s"
                       : "");
      row("    rss_mb per agent (median)", num(v["rss_mb"], "%.1f"), num(raw.value("rss_mb", json(nullptr)), "%.1f"),
          num(v["ratio_rss"], "%.2f"), "< 12 MB");
    }
  if (r.contains("secure")) {
    // Columns: secure, plain, secure / plain.
    const auto& rt = r["secure"]["roundtrip_us"];
    row("(g) secure: round trip median, us", num(rt["secure"]["median"], "%.1f"),
        num(rt["plain"]["median"], "%.1f") + " plain", num(rt["ratio_median"], "%.2f"), "");
    row("    p99, us", num(rt["secure"]["p99"], "%.1f"), num(rt["plain"]["p99"], "%.1f") + " plain",
        num(rt["ratio_p99"], "%.2f"), "");
    for (const char* mode : {"secure_sign", "secure_none"})
      if (rt.contains(mode))
        row(std::string("    median, us, data ") +
                (std::string(mode) == "secure_sign" ? "signed only" : "not protected"),
            num(rt[mode]["median"], "%.1f"), num(rt["plain"]["median"], "%.1f") + " plain", "", "");
    for (const auto& [k, v] : r["secure"]["startup"].items()) {
      if (!v.contains("secure")) continue;
      row("(g) secure: start-up ready_s, " + k + " agents", num(v["secure"]["ready_s"], "%.2f"),
          num(v["plain"]["ready_s"], "%.2f") + " plain", num(v["ratio_ready"], "%.2f"), "");
      row("    lock-step steps/s", num(v["secure"]["steps_per_s"], "%.1f"),
          num(v["plain"]["steps_per_s"], "%.1f") + " plain", num(v["ratio_steps_per_s"], "%.2f"), "");
      row("    credentials made in, s", num(v["secure"]["credentials_s"], "%.3f"), "", "", "");
    }
  }
  if (r.contains("idle_wait")) {
    const auto& v = r["idle_wait"];
    row("(i) wall-clock agent idle, waiting, CPU-s/s",
        v.contains("error")
            ? v["error"].get<std::string>()
            : num(v["cpu_per_s"], "%.4f") + " (" + num(v["cpu_s"], "%.2f") + " in " + num(v["wall_s"], "%.0f") + " s)",
        "", "", "< 0.075");
  }
  if (r.contains("formation"))
    for (const auto& [k, v] : r["formation"].items()) {
      if (v.contains("error")) {
        row("(f) group formation, " + k + " agents", "error", "n/a", "", v["error"].get<std::string>());
        continue;
      }
      row("(f) request->commit p50 / p99 ms, " + k + " agents",
          num(v["request_to_commit_ms"]["p50"], "%.0f") + " / " + num(v["request_to_commit_ms"]["p99"], "%.0f"), "n/a",
          "", "");
    }
  if (r.contains("sweep"))
    for (const auto& [k, v] : r["sweep"].items()) {
      if (v.contains("error")) {
        row("(j) in-process sweep, " + k, "error", "n/a", "", v["error"].get<std::string>());
        continue;
      }
      row("(j) sweep " + k + ", " + num(v["agents"], "%.0f") + " agents, episodes/min",
          num(v["episodes_per_min"], "%.2f") + " (" + num(v["mean_steps"], "%.0f") + " steps)", "n/a", "",
          v["agents"].get<int>() >= 10000 ? ">= 1" : "");
    }
  if (r.contains("scaling")) o << format_scaling(r["scaling"]);
  o << "\nruns and logs: " << r["bench_dir"].get<std::string>() << " (" << num(r["wall_time_s"], "%.0f") << " s)\n";
  return o.str();
}

}  // namespace swarm::bench
