#pragma once
// Seeded fault schedules for the group-formation protocol on the simulated network: random
// swarm, random lossy / duplicating / reordering network, requests for help at random times,
// crashes (with or without restart), pauses longer or shorter than the lease, dissolves, leaves
// and merges. Safety is checked after every event; liveness (every request ends) and agreement
// after the network heals.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/core/random.hpp"
#include "swarm/groups/simnet.hpp"

namespace swarm::groups::testing {

struct ScheduleResult {
  std::uint64_t seed = 0;
  bool ok = true;
  std::string failure;  // first violation, with the time and the event that caused it
  std::size_t requests = 0, committed = 0, refused = 0;
  std::size_t refused_busy = 0;     // asked while already member / reserved / requesting
  std::size_t refused_too_few = 0;  // fewer free agents than the observable minimum
  std::size_t refused_timeout = 0;  // request_timeout reached below the observable minimum
  std::size_t events = 0;
  std::uint64_t messages = 0;
  std::array<std::size_t, 10> kinds{};  // GroupEvent::Kind counts (coverage)
  std::string summary;
};

inline Config schedule_config() { return Config{}; }

// Runs one schedule; `trace` keeps the full trace (for replaying a failing seed).
inline ScheduleResult run_schedule(std::uint64_t seed, bool trace = false) {
  ScheduleResult res;
  res.seed = seed;
  Rng rng(derive_seed(seed, {1}));
  const int n = 5 + static_cast<int>(rng() % 8);  // 5..12 agents
  std::vector<Vec3> pos;
  for (int i = 0; i < n; ++i) pos.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10), 0.0);
  NetConfig net;
  net.loss = rng.uniform(0.0, 0.3);
  net.duplicate = rng.uniform(0.0, 0.1);
  net.delay_min_s = 0.0005;
  net.delay_max_s = rng.uniform(0.001, 0.08);
  const Config cfg = schedule_config();
  net.clock_skew_s = rng.uniform(0.0, 0.9 * cfg.clock_margin_s);
  SimNet sim(seed, cfg, pos, net);
  sim.trace_enabled = trace;
  std::size_t events = 0;
  sim.after_event = [&](const std::string& what) {
    ++events;
    if (!res.ok) return;
    const std::string v = sim.safety_violation();
    if (!v.empty()) {
      std::ostringstream o;
      o << "SAFETY at t=" << sim.now() << " after '" << what << "': " << v;
      res.ok = false;
      res.failure = o.str();
    }
  };

  // The schedule: one action per slot of 0.1 s, chosen at random, during the active phase.
  const double active_s = 5.0;
  struct Pause {
    int agent;
    double until;
  };
  std::vector<Pause> pauses;
  struct Restart {
    int agent;
    double at;
  };
  std::vector<Restart> restarts;
  const double p_request = rng.uniform(0.03, 0.12);
  const double p_fault = rng.uniform(0.0, 0.05);
  const double p_dissolve = rng.uniform(0.0, 0.02);
  const double p_merge = rng.uniform(0.0, 0.02);
  const bool report_lost = rng.uniform() < 0.5;  // the transport also reports deaths
  auto pick = [&]() { return static_cast<msg::AgentId>(1 + rng() % n); };
  while (sim.now() < active_s) {
    for (int k = 0; k < 5; ++k) sim.step();
    for (auto it = pauses.begin(); it != pauses.end();)
      if (sim.now() >= it->until) {
        sim.resume(it->agent);
        it = pauses.erase(it);
      } else
        ++it;
    for (auto it = restarts.begin(); it != restarts.end();)
      if (sim.now() >= it->at) {
        sim.restart(it->agent);
        it = restarts.erase(it);
      } else
        ++it;
    if (rng.uniform() < p_request) {
      // Mostly free agents ask (sometimes several at once, competing for the same neighbours);
      // sometimes anyone (a member or reserved agent asking is refused at once, with a reason).
      const int burst = rng.uniform() < 0.3 ? 2 + static_cast<int>(rng() % 3) : 1;
      for (int b = 0; b < burst; ++b) {
        std::vector<msg::AgentId> free;
        for (int i = 1; i <= n; ++i)
          if (sim.running(i) && sim.agent(i)->role() == Role::Free) free.push_back(i);
        const auto a = !free.empty() && rng.uniform() < 0.85 ? free[rng() % free.size()] : pick();
        sim.request_help(a, 2 + static_cast<std::uint32_t>(rng() % 4), "schedule");  // 2..5
      }
    }
    if (rng.uniform() < p_fault) {
      const auto a = pick();
      const double u = rng.uniform();
      if (u < 0.5 && !sim.crashed(a)) {
        sim.crash(a);
        if (report_lost) sim.report_lost(a);
        if (rng.uniform() < 0.7) restarts.push_back({static_cast<int>(a), sim.now() + rng.uniform(0.05, 2.0)});
      } else if (sim.running(a)) {
        sim.pause(a);
        pauses.push_back({static_cast<int>(a), sim.now() + rng.uniform(0.05, 1.5)});
      }
    }
    if (rng.uniform() < p_dissolve) {
      const auto a = pick();
      if (rng.uniform() < 0.7)
        sim.dissolve(a);
      else
        sim.leave(a);
    }
    if (rng.uniform() < p_merge) {
      // two groups' estimators, if there are two groups
      std::vector<std::pair<msg::GroupId, msg::AgentId>> heads;
      for (int i = 1; i <= n; ++i) {
        const auto* m = sim.agent(i);
        if (m && sim.running(i) && m->is_estimator(sim.now())) heads.push_back({m->group()->group_id, i});
      }
      if (heads.size() >= 2 && heads[0].first != heads[1].first)
        sim.request_merge(heads[0].second, heads[1].first, heads[1].second);
    }
    if (!res.ok) break;
  }
  // Heal: resume and restart everyone, stop losing messages, let the protocol settle.
  for (auto& p : pauses) sim.resume(p.agent);
  for (auto& r : restarts) sim.restart(r.agent);
  NetConfig healed = net;
  healed.loss = 0.0;
  healed.duplicate = 0.0;
  sim.set_net(healed);
  const double settle_s = cfg.request_timeout_s + 2 * cfg.lease_s + cfg.merge_timeout_s + 2.0;
  for (double t = 0; t < settle_s && res.ok; t += sim.dt()) sim.step();

  // Liveness: every request ended, within the bound (plus the time its requester was paused).
  // A request starts asking after the requester's quiet period (<= lease + margin), then ends
  // by request_timeout; one more step of tick granularity.
  const double bound = cfg.request_timeout_s + cfg.lease_s + cfg.clock_margin_s + 0.1;
  for (const auto& r : sim.requests()) {
    ++res.requests;
    if (r.requester_crashed) continue;
    if (!res.ok) break;
    if (!r.ended) {
      std::ostringstream o;
      o << "LIVENESS: request of agent " << r.agent << " at t=" << r.time_s << " never ended";
      res.ok = false;
      res.failure = o.str();
      break;
    }
    const double took = r.end_time_s - r.time_s - sim.paused_time(r.agent, r.time_s, r.end_time_s);
    if (took > bound) {
      std::ostringstream o;
      o << "LIVENESS: request of agent " << r.agent << " at t=" << r.time_s << " took " << took << " s > bound "
        << bound << " s (" << r.reason << ")";
      res.ok = false;
      res.failure = o.str();
      break;
    }
    if (r.committed) {
      ++res.committed;
    } else {
      ++res.refused;
      if (r.reason.rfind("cannot request", 0) == 0)
        ++res.refused_busy;
      else if (r.reason.rfind("no more free", 0) == 0)
        ++res.refused_too_few;
      else if (r.reason.rfind("timed out", 0) == 0)
        ++res.refused_timeout;
    }
    if (!r.committed && r.reason.empty()) {
      res.ok = false;
      res.failure = "LIVENESS: refusal without a reason";
    }
  }
  if (res.ok) {
    const std::string v = sim.convergence_violation();
    if (!v.empty()) {
      std::ostringstream o;
      o << "AGREEMENT at t=" << sim.now() << " after healing: " << v;
      res.ok = false;
      res.failure = o.str();
    }
  }
  res.events = events;
  for (const auto& e : sim.events()) ++res.kinds[static_cast<std::size_t>(e.event.kind) % 10];
  res.messages = sim.messages_sent();
  if (trace || !res.ok) {
    std::ostringstream o;
    o << "seed " << seed << ": " << n << " agents, loss " << net.loss << ", dup " << net.duplicate
      << ", delay <= " << net.delay_max_s << " s, clock skew <= " << net.clock_skew_s << " s\n";
    if (trace)
      for (const auto& l : sim.trace) o << "  " << l << "\n";
    res.summary = o.str();
  }
  return res;
}

inline long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

}  // namespace swarm::groups::testing
