// (a) the pose -> reading round trip through swarm-field-service beside raw DDS ping-pong and
// ddsperf, and (b) the accuracy of an injected latency.
#include "harness.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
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

namespace {
// While it lives, the kernel's PM QoS latency limit is 0, so that idle processors poll instead of
// halting (the request ends when the file is closed, by this or by the process's exit). On this
// 2-core VM (cpuidle driver haltpoll) a sample that reaches a halted core waits for its wake-up:
// ddsperf's listener round trip is 20-25 us with a core kept busy and 70-95 us on an idle machine,
// and within one bench run one phase can find the cores awake and the next halted (ddsperf 24.9
// us, swarm 89 us, in the same run). With the limit held, four runs gave ddsperf 20-25 us.
class PollIdle {
 public:
  explicit PollIdle(bool want) {
    if (!want) {
      status_ = {{"poll", false}, {"why", "--no-poll-idle"}};
      return;
    }
    fd_ = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t zero = 0;
    if (fd_ >= 0 && ::write(fd_, &zero, sizeof zero) == static_cast<ssize_t>(sizeof zero)) {
      status_ = {{"poll", true}, {"how", "/dev/cpu_dma_latency held at 0 during (a) and (b)"}};
      return;
    }
    status_ = {{"poll", false}, {"why", std::string("/dev/cpu_dma_latency: ") + std::strerror(errno)}};
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  ~PollIdle() {
    if (fd_ >= 0) ::close(fd_);
  }
  PollIdle(const PollIdle&) = delete;
  PollIdle& operator=(const PollIdle&) = delete;
  const json& status() const { return status_; }

 private:
  int fd_ = -1;
  json status_;
};
}  // namespace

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
  std::optional<PollIdle> idle;
  if (b.want("roundtrip") || b.want("latency")) {
    idle.emplace(b.opts().poll_idle);
    result["cpu_idle"] = idle->status();
  }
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
