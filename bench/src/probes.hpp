#pragma once
// The DDS side of `swarm bench`: processes' traffic measured from outside the agents, with
// swarm's own topics, QoS and wrappers (swarm_dds).
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace swarm::bench {

struct RoundTrips {
  std::vector<double> rtt_us;        // pose written -> its reading taken, per sample
  std::vector<double> sched_err_us;  // |reading published - (pose published + configured)| (the world's lateness)
  int lost = 0;                      // no reading within 2 s + the configured latency
};

// Acts as agent 0 of a one-agent world whose field service runs in `domain`: writes a pose, waits
// for its reading, `warmup + samples` times. Throws std::runtime_error when the field service
// never answers the first pose (within 30 s).
// `secure`: as agent 0 of a secure run (dds_config then holds agent-0's credentials).
RoundTrips pose_reading_round_trips(int domain, const std::string& dds_config, int samples, int warmup,
                                    double configured_ms, bool secure = false);

struct DeadlineMisses {
  std::uint64_t agent_steps = 0;  // agent-steps judged (the last step of each agent is not)
  std::uint64_t late_reply = 0;   // the reading of step k left the world after the agent's next tick
  std::uint64_t no_reply = 0;     // no reading of step k at all
  std::uint64_t late_tick = 0;    // the agent's pose k came > 1.5 periods after its pose k-1
  std::uint64_t agents = 0;
  std::uint64_t misses() const { return late_reply + no_reply + late_tick; }
};

// Watches a wall-clock run in `domain` (swarm/pose and every agent's swarm/reading) on a thread
// of its own, and judges each agent-step by the writers' source timestamps, so that this
// observer's own scheduling delays do not count.
class DeadlineObserver {
 public:
  DeadlineObserver(int domain, std::string dds_config, double period_s);
  ~DeadlineObserver();
  DeadlineObserver(const DeadlineObserver&) = delete;
  DeadlineObserver& operator=(const DeadlineObserver&) = delete;
  DeadlineMisses finish();  // stops the thread and judges

 private:
  void loop();
  std::string dds_config_;
  int domain_;
  double period_s_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ready_{false};
  // (agent, step, source timestamp ns)
  struct Stamp {
    std::uint32_t agent;
    std::uint64_t step;
    std::int64_t t_ns;
  };
  std::vector<Stamp> poses_, readings_;
  std::thread thread_;
};

}  // namespace swarm::bench
