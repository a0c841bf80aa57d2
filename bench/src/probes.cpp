#include "probes.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>

#include "swarm/dds/listener.hpp"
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

  // The reading is taken in the thread that received it, and the next pose is written from there
  // (docs/ARCHITECTURE.md, "The critical path": the world and the agents do the same). This
  // thread only starts the chain, ends it, and restarts it after a lost reading.
  struct Chain {
    std::mutex mu;
    std::condition_variable cv;
    msg::Pose pose;
    Clock::time_point t0{};
    int done = 0;  // readings received of steps 1..
    bool step0 = false;
  } c;
  c.pose.agent_id = 0;
  c.pose.incarnation = 0;
  c.pose.mode = msg::Mode::Individual;
  c.pose.position = Vec3(0.0, 0.0, 0.0);  // far from the bowl's source at (10, 10): the world never stops
  const int total = warmup + samples;
  RoundTrips out;
  // Under c.mu: writes the pose of `step`, timed from now.
  const auto send = [&](msg::Step step) {
    c.pose.step = step;
    c.pose.time_s = runtime::wall_seconds();
    c.t0 = Clock::now();
    poses.write(c.pose);
  };
  dds::DataListener listener([&](dds_entity_t) {
    std::lock_guard<std::mutex> l(c.mu);
    for (auto& s : readings.take()) {
      if (!s.valid || s.data.step != c.pose.step) continue;
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - c.t0).count();
      if (c.pose.step == 0) {
        c.step0 = true;
      } else {
        ++c.done;
        if (c.done > warmup) {
          out.rtt_us.push_back(us);
          // The world's own lateness: when it published the reading against when it was due (the
          // pose's publication, stamped just before the write, plus the configured latency).
          out.sched_err_us.push_back(std::abs((s.data.delivered_time_s - c.pose.time_s) * 1e6 - configured_ms * 1e3));
        }
      }
      if (c.step0 && c.done + out.lost < total) send(c.pose.step + 1);
      // This thread is woken only for what it waits for (step 0, the end): a wake-up per round
      // trip would put it, and its retaking of c.mu, on the chain's critical path.
      if (c.pose.step == 0 || c.done + out.lost >= total) c.cv.notify_one();
    }
  });
  listener.attach(readings);
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(2.0 + configured_ms / 1000.0));
  std::unique_lock<std::mutex> l(c.mu);
  // Step 0: the world learns of this agent (discovery included, not timed).
  send(0);
  if (!c.cv.wait_for(l, std::chrono::seconds(30), [&] { return c.step0; }))
    throw std::runtime_error("the field service did not answer within 30 s (see its log in the bench folder)");
  while (c.done + out.lost < total) {
    const int progress = c.done + out.lost;
    if (c.cv.wait_for(l, timeout, [&] { return c.done + out.lost >= total; })) break;
    if (c.done + out.lost != progress) continue;  // the chain went on
    ++out.lost;                                   // no reading of this step for `timeout`: go on with the next one
    if (c.done + out.lost < total) send(c.pose.step + 1);
  }
  l.unlock();
  listener.detach();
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
