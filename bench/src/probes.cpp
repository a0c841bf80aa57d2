#include "probes.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "swarm/dds/topics.hpp"
#include "swarm/runtime/clock.hpp"

namespace swarm::bench {
using Clock = std::chrono::steady_clock;

RoundTrips pose_reading_round_trips(int domain, const std::string& dds_config, int samples, int warmup,
                                    double configured_ms, bool secure) {
  dds::ParticipantOptions po;
  po.domain = static_cast<dds_domainid_t>(domain);
  po.config = dds_config;
  po.identity = "agent-0";  // it stands in for agent 0: the field service accepts its poses by this identity
  if (secure) po.security = dds::Security::secure;
  dds::Participant p(po);
  dds::Writer<msg::Pose> poses(p);
  dds::Reader<msg::Reading> readings(p, dds::agent_partition(0));
  dds::WaitSet ws(p);
  ws.attach(readings);

  msg::Pose pose;
  pose.agent_id = 0;
  pose.incarnation = 0;
  pose.mode = msg::Mode::Individual;
  pose.position = Vec3(0.0, 0.0, 0.0);  // far from the bowl's source at (10, 10): the world never stops
  RoundTrips out;
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(2.0 + configured_ms / 1000.0));
  // Returns the reading of `step`, waiting at most `limit`.
  const auto await = [&](msg::Step step, Clock::duration limit, Clock::time_point t0) -> std::optional<msg::Reading> {
    while (Clock::now() - t0 < limit) {
      ws.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(limit - (Clock::now() - t0)));
      for (auto& s : readings.take())
        if (s.valid && s.data.step == step) return s.data;
    }
    return std::nullopt;
  };
  // Step 0: the world learns of this agent (discovery included, not timed).
  pose.step = 0;
  pose.time_s = runtime::wall_seconds();
  poses.write(pose);
  if (!await(0, std::chrono::seconds(30), Clock::now()))
    throw std::runtime_error("the field service did not answer within 30 s (see its log in the bench folder)");
  for (int i = 1; i <= warmup + samples; ++i) {
    pose.step = static_cast<msg::Step>(i);
    pose.time_s = runtime::wall_seconds();
    const auto t0 = Clock::now();
    poses.write(pose);
    const auto r = await(pose.step, timeout, t0);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (!r) {
      ++out.lost;
      continue;
    }
    if (i <= warmup) continue;
    out.rtt_us.push_back(us);
    // The world's own lateness: when it published the reading against when it was due (the pose's
    // publication, stamped just before the write, plus the configured latency).
    out.sched_err_us.push_back(std::abs((r->delivered_time_s - pose.time_s) * 1e6 - configured_ms * 1e3));
  }
  return out;
}

DeadlineObserver::DeadlineObserver(int domain, std::string dds_config, double period_s)
    : dds_config_(std::move(dds_config)), domain_(domain), period_s_(period_s) {
  thread_ = std::thread([this] { loop(); });
  while (!ready_) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

DeadlineObserver::~DeadlineObserver() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void DeadlineObserver::loop() {
  dds::ParticipantOptions po;
  po.domain = static_cast<dds_domainid_t>(domain_);
  po.config = dds_config_;
  po.identity = "tool-bench";
  dds::Participant p(po);
  dds::Reader<msg::Pose> poses(p);
  dds::Reader<msg::Reading> readings(p, dds::kAllAgentsPartition);
  dds::WaitSet ws(p);
  ws.attach(poses);
  ws.attach(readings);
  ready_ = true;
  while (!stop_) {
    ws.wait(std::chrono::milliseconds(50));
    for (auto& s : poses.take())
      if (s.valid) poses_.push_back({s.data.agent_id, s.data.step, s.source_timestamp_ns});
    for (auto& s : readings.take())
      if (s.valid && !s.data.dropped) readings_.push_back({s.data.agent_id, s.data.step, s.source_timestamp_ns});
  }
}

DeadlineMisses DeadlineObserver::finish() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // By agent: step -> when its pose was written / when its reading was written.
  std::map<std::uint32_t, std::map<std::uint64_t, std::int64_t>> pose_at, reading_at;
  for (const auto& s : poses_) pose_at[s.agent].try_emplace(s.step, s.t_ns);
  for (const auto& s : readings_) reading_at[s.agent].try_emplace(s.step, s.t_ns);
  const auto period_ns = static_cast<std::int64_t>(period_s_ * 1e9);
  DeadlineMisses m;
  for (const auto& [agent, steps] : pose_at) {
    ++m.agents;
    for (auto it = steps.begin(); it != steps.end(); ++it) {
      const auto next = std::next(it);
      if (it->first == 0 || next == steps.end()) continue;  // the start pose and the last step
      ++m.agent_steps;
      const auto prev = std::prev(it);
      // (Pose 0 is written at start-up, before the world's clock runs: the gap 0 -> 1 is no tick.)
      if (prev->first != 0 && prev->first + 1 == it->first && it->second - prev->second > period_ns * 3 / 2)
        ++m.late_tick;
      const auto& rs = reading_at[agent];
      const auto r = rs.find(it->first);
      if (r == rs.end())
        ++m.no_reply;
      else if (r->second > it->second + period_ns)
        ++m.late_reply;
    }
  }
  return m;
}

}  // namespace swarm::bench
