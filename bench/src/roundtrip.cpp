// (a) the pose -> reading round trip through swarm-field-service beside raw DDS ping-pong and
// ddsperf, and (b) the accuracy of an injected latency.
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

RoundTrips Bench::field_service_round_trips(const std::string& name, double latency_ms, int samples, int warmup,
                                            bool secure, security::DataProtection data) const {
  runtime::DomainLease lease;
  const std::string sc = scenario(name, 1, "{mode: wallclock, rate_hz: 1}", 1000000, latency_ms);
  const fs::path run_dir = dir_ / name;
  fs::remove_all(run_dir);
  fs::create_directories(run_dir);
  std::optional<security::RunCredentials> creds;
  if (secure)
    creds.emplace(
        security::RunCredentials::create(run_dir / "security", lease.domain(), {"field_service", "agent-0"}, data));
  const auto uri = [&](const std::string& who) {
    return creds ? uri_for(2) + ",file://" + creds->config_file(who).string() : uri_for(2);
  };
  launcher::Supervisor sup;
  launcher::ChildSpec world = child(
      name + "-field_service",
      {bin_ + "/swarm-field-service", "--scenario", sc, "--agents", "1", "--seed", "1", "--run-dir", run_dir.string(),
       "--log-level", "info", "--domain", std::to_string(lease.domain()), "--start-timeout", "60"},
      2);
  if (secure) {
    world.argv.insert(world.argv.end(), {"--security", "secure"});
    world.env = {"CYCLONEDDS_URI=" + uri("field_service")};
  }
  sup.start(world);
  RoundTrips r;
  try {
    r = pose_reading_round_trips(lease.domain(), uri("agent-0"), samples, warmup, latency_ms, secure);
  } catch (...) {
    sup.stop_all(std::chrono::milliseconds(3000));
    throw;
  }
  sup.stop_all(std::chrono::milliseconds(5000));
  return r;
}

void roundtrip_bench(const Bench& b, json& result) {
  const bool quick = b.opts().quick;
  // (a) pose -> reading round trip, beside raw DDS ping-pong.
  json raw = nullptr;
  if (b.want("roundtrip") || b.want("latency")) {
    b.say("raw Cyclone DDS ping-pong (two processes, reliable) ...");
    raw = b.raw_pingpong(quick ? 500 : 5000);
    result["raw_roundtrip_us"] = {
        {"median", raw["median_us"]}, {"p99", raw["p99_us"]}, {"samples", raw["samples"]}, {"receive", "listener"}};
  }
  if (b.want("roundtrip")) {
    // The machine's limit: Cyclone's own ddsperf, both receive paths (listener: taken in the
    // receiving thread; waitset: handed to an application thread, as swarm's processes do).
    json limit = json::object();
    for (const std::string mode : {"listener", "waitset"}) {
      b.say("ddsperf ping/pong (Cyclone's own), " + mode + " ...");
      limit[mode] = b.ddsperf_pingpong(quick ? 3.0 : 10.0, mode);
    }
    result["ddsperf_roundtrip_us"] = limit;
    // The raw side as it was until issue 25: taken from a wait set, as swarm's processes did.
    b.say("raw Cyclone DDS ping-pong from a wait set ...");
    const json rw = b.raw_pingpong(quick ? 500 : 5000, 0.0, Bench::Receive::waitset);
    result["raw_waitset_roundtrip_us"] = {
        {"median", rw["median_us"]}, {"p99", rw["p99_us"]}, {"samples", rw["samples"]}};
    b.say("pose -> reading round trip through swarm-field-service ...");
    const RoundTrips rt = b.field_service_round_trips("roundtrip", 0.0, quick ? 500 : 5000, quick ? 50 : 200);
    const double med = quantile(rt.rtt_us, 0.5), p99 = quantile(rt.rtt_us, 0.99);
    result["roundtrip_us"] = {{"median", med}, {"p99", p99}, {"samples", rt.rtt_us.size()}, {"lost", rt.lost}};
    result["ratio_median"] = ratio(med, raw["median_us"].get<double>());
    result["ratio_p99"] = ratio(p99, raw["p99_us"].get<double>());
    const json& best = limit["listener"];
    if (best.contains("median_us")) {
      result["ratio_median_ddsperf"] = ratio(med, best["median_us"].get<double>());
      result["ratio_p99_ddsperf"] = ratio(p99, best["p99_us"].get<double>());
    }
  }

  // (b) injected latency accuracy.
  if (b.want("latency")) {
    json lat = json::object();
    for (const double ms : quick ? std::vector<double>{1.0} : std::vector<double>{1.0, 5.0, 50.0}) {
      b.say("injected latency " + std::to_string(static_cast<int>(ms)) + " ms ...");
      const int n = quick ? 100 : (ms >= 50.0 ? 100 : 500);
      const RoundTrips rt =
          b.field_service_round_trips("latency-" + std::to_string(static_cast<int>(ms)) + "ms", ms, n, 10);
      std::vector<double> err;
      for (double us : rt.rtt_us) err.push_back(std::abs(us - ms * 1000.0));
      const json raw_delay = b.raw_pingpong(n, ms);
      lat[std::to_string(static_cast<int>(ms)) + "ms"] = {
          {"configured_ms", ms},
          {"abs_error_us", {{"p50", quantile(err, 0.5)}, {"p99", quantile(err, 0.99)}}},
          {"raw_abs_error_us",
           {{"p50", raw_delay.value("abs_error_p50_us", json(nullptr))},
            {"p99", raw_delay.value("abs_error_p99_us", json(nullptr))}}},
          {"field_service_timer_error_us",
           {{"p50", quantile(rt.sched_err_us, 0.5)}, {"p99", quantile(rt.sched_err_us, 0.99)}}},
          {"samples", rt.rtt_us.size()},
          {"lost", rt.lost}};
    }
    result["latency_accuracy"] = lat;
  }
}

}  // namespace swarm::bench
