#pragma once
// What the benchmarks of `swarm bench` share: Bench (where runs go, where the executables are,
// which DDS configuration every process gets, the scenario and the children of a run, and the
// patterns measured: raw Cyclone DDS and ddsperf in raw_patterns.cpp, swarm's round trip in
// roundtrip.cpp, `swarm run` in harness.cpp) and the helpers that read the results. run_bench
// (bench.cpp) runs one family of benchmarks after the other, one file each: roundtrip.cpp (a, b),
// lockstep.cpp (c, e, h), secure.cpp (g), wallclock.cpp (d), formation.cpp (f), scaling.cpp
// (`--scaling`).
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "probes.hpp"
#include "swarm/bench/bench.hpp"
#include "swarm/dds/config.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/security/credentials.hpp"

namespace swarm::bench {

using Clock = std::chrono::steady_clock;

// Seconds since t.
double since(Clock::time_point t);
// A JSON file, null when it is missing or does not parse.
nlohmann::json read_json(const std::filesystem::path& p);
// The first executable called `name` on PATH; "" when there is none.
std::string find_in_path(const std::string& name);
// Polls `sup` until its child `name` has exited (true), or the bench is interrupted or `timeout`
// has passed (false).
bool wait_for_child(launcher::Supervisor& sup, const std::string& name, std::chrono::duration<double> timeout);
// The last line of a file that parses as a JSON object (a tool's result line).
nlohmann::json last_json_line(const std::filesystem::path& p);
// The 1-minute load average (/proc/loadavg).
double load_average();
// swarm / raw, null without a positive raw figure.
nlohmann::json ratio(double swarm, double raw);
// Steps per second of a lock-step run: the field service's steps between "all agents present"
// (the clock starts) and "stop at step K", from its log.
nlohmann::json lockstep_rate(const std::filesystem::path& run_dir);
// The start-up figures of a `swarm run` summary.
nlohmann::json startup_of(const nlohmann::json& summary);

// Everything the benchmarks share: where runs go, where the executables are, which DDS
// configuration every process gets.
class Bench {
 public:
  explicit Bench(const BenchOptions& o);

  bool want(const std::string& what) const { return opts_.only.empty() || opts_.only.count(what) > 0; }
  void say(const std::string& s) const {
    if (opts_.progress) opts_.progress(s);
  }
  const BenchOptions& opts() const { return opts_; }
  const std::filesystem::path& dir() const { return dir_; }

  // The DDS config of the bench's own participants and children: the user's, or the shipped one
  // sized to a run of `processes` (dds::sizing_fragment, as `swarm run` does).
  std::string uri_for(int processes) const {
    if (user_uri_) return *user_uri_;
    return shipped_uri_ + "," + dds::sizing_fragment(processes);
  }

  // The clock of the lock-step runs of (c), (e), (g), (h) and --scaling. `start: met`: the world's
  // first step waits until every agent has seen every other's pose, so that the start-up ends
  // before the stepping, whatever the load: (e)'s ready time is there even when the stepping
  // would be over before discovery (a loaded machine), and (c)'s steps/s, like the raw side's,
  // carry no discovery traffic.
  static constexpr const char* kLockstepClock = "{mode: lockstep, start: met, dt: 0.1, step_timeout_s: 30}";

  // A gradient scenario of `agents` agents in RUN/name.yaml; its path.
  std::string scenario(const std::string& name, int agents, const std::string& clock, int max_steps, double latency_ms,
                       int per_process = 1) const;
  // A child of the bench with its logs in the bench's folder and the DDS config for `processes`.
  launcher::ChildSpec child(const std::string& name, std::vector<std::string> argv, int processes) const;

  // ---- raw Cyclone DDS (raw_patterns.cpp) ------------------------------------------------------
  // Where the raw processes take a sample: in Cyclone's receive thread, answering from there (the
  // fastest path, ddsperf's listener mode), or from a wait set in their main thread.
  enum class Receive { listener, waitset };
  // With delay_ms: the pong sleeps that long before it answers (the injected-latency pattern, (b)).
  nlohmann::json raw_pingpong(int count, double delay_ms = 0.0, Receive rx = Receive::listener) const;
  // Cyclone's own ping-pong (ddsperf, Debian's cyclonedds-tools) for `seconds`, in `mode`
  // (listener: the sample is answered in the thread that received it; waitset: from an
  // application thread), with the run's configuration: the machine's best round trip.
  nlohmann::json ddsperf_pingpong(double seconds, const std::string& mode) const;
  // N plain-DDS processes that must each see every other's transient-local sample, all started at once.
  nlohmann::json raw_mesh(int n, double timeout_s) const;
  // One raw `world` and N raw `agent` processes: the lock-step pattern (rate_hz 0) or the
  // wall-clock one, in plain DDS. Returns the world's result line (or {"error": ...}).
  nlohmann::json raw_world(int n, int steps, double rate_hz, Receive rx = Receive::listener) const;

  // ---- swarm: the field service answering one probe agent (roundtrip.cpp) ----------------------
  // `secure`: both with DDS Security (credentials made in RUN/security, as `swarm run --secure`).
  RoundTrips field_service_round_trips(const std::string& name, double latency_ms, int samples, int warmup,
                                       bool secure = false,
                                       security::DataProtection data = security::DataProtection::encrypt) const;

  // ---- swarm run --------------------------------------------------------------------------------
  // `start_timeout_s`: how long the world waits for every agent to appear (`--start-timeout`).
  launcher::RunOutcome run(const std::string& scenario_path, const std::string& name, std::optional<int> domain,
                           bool secure = false, double start_timeout_s = 170.0) const;

  const std::string& bin() const { return bin_; }

 private:
  BenchOptions opts_;
  std::filesystem::path dir_;
  std::string bin_;
  std::optional<std::string> user_uri_;
  std::string shipped_uri_;
};

// The benchmark families, in the order run_bench runs them; each adds its keys to `result` when
// the options want it.
// (a) pose -> reading round trip beside raw DDS and ddsperf, (b) injected latency accuracy.
void roundtrip_bench(const Bench& b, nlohmann::json& result);
// (c) lock-step steps per second; returns (e) start-up and RSS of the same runs, by agent count.
nlohmann::json lockstep_bench(const Bench& b, nlohmann::json& result);
// (h) pack mode.
void pack_bench(const Bench& b, nlohmann::json& result);
// (e) with raw DDS start-up beside it: result["startup"].
void startup_bench(const Bench& b, nlohmann::json startup, nlohmann::json& result);
// (g) secure mode.
void secure_bench(const Bench& b, nlohmann::json& result);
// (d) wall-clock deadline misses.
void wallclock_bench(const Bench& b, nlohmann::json& result);
// (f) group formation.
void formation_bench(const Bench& b, nlohmann::json& result);
// (j) in-process sweeps of thousands of agents (sweep_bench.cpp).
void sweep_bench(const Bench& b, nlohmann::json& result);
// `--scaling`: start-up, CPU, datagrams and RSS over a list of sizes, raw DDS beside (scaling.cpp).
void scaling_bench(const Bench& b, nlohmann::json& result);

}  // namespace swarm::bench
