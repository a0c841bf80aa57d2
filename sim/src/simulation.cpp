#include "swarm/sim/simulation.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "swarm/agent/from_scenario.hpp"
#include "swarm/agent/membership.hpp"
#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"

namespace swarm::sim {
namespace {

// The group-formation protocol of every agent on one in-memory bus with a virtual clock.
class GroupBus {
 public:
  GroupBus(const std::vector<agent::AgentLogic>& agents, EpisodeResult& out) : out_(out) {
    const auto n = static_cast<int>(agents.size());
    for (int i = 0; i < n; ++i)  // the in-process run is lock-step
      members_.emplace_back(static_cast<msg::AgentId>(i), agent::group_config(agents[static_cast<std::size_t>(i)].config(), true));
    refused_.assign(static_cast<std::size_t>(n), 0);
    refusal_.assign(static_cast<std::size_t>(n), "");
    memberships_.resize(static_cast<std::size_t>(n));
  }
  double now() const { return now_; }
  void set_step(msg::Step k) {
    step_ = k;
    for (auto& m : members_) m.set_step(k);
  }
  // Advance the clock to t, ticking every kTick while any agent is in the protocol.
  void advance_to(double t) {
    while (now_ + kTick <= t) {
      now_ += kTick;
      if (active()) tick();
    }
    if (t > now_) now_ = t;
  }
  // One slice of protocol time (a waiting step lets the protocol run).
  void slice() {
    now_ += kTick;
    tick();
  }
  void on_pose(const msg::Pose& p) {
    for (auto& m : members_) m.on_pose(p, now_);
  }
  void request_help(std::size_t i, std::uint32_t n_min, const std::string& reason, std::vector<msg::AgentId> preferred) {
    members_[i].request_help(n_min, now_, reason, std::move(preferred));
    flush();
  }
  void dissolve(std::size_t i, const std::string& reason) {
    members_[i].dissolve(now_, reason);
    flush();
  }
  void request_merge(std::size_t i, const agent::MergeRequest& m) {
    members_[i].request_merge(m.other_group, m.other_leader, now_, m.reason);
    flush();
  }
  const agent::Membership& membership(std::size_t i) {
    agent::assign_membership(memberships_[i], members_[i], refused_[i], refusal_[i]);
    return memberships_[i];
  }
  msg::GroupId group_id(std::size_t i) const {
    const groups::GroupView* g = members_[i].group_view();  // (members only)
    return g ? g->group_id : 0;
  }

 private:
  // Half the heartbeat interval (the protocol's requirement, group_member.hpp), and no more than
  // Config::clock_margin_s (tick period plus skew; there is no skew here).
  static constexpr double kTick = 0.05;
  bool active() const {
    for (const auto& m : members_)
      if (m.role() != groups::Role::Free || m.group_view()) return true;
    return false;
  }
  void tick() {
    for (auto& m : members_) m.tick(now_);
    flush();
  }
  // Deliver every outbox at once, in id order, until the bus is quiet.
  void flush() {
    for (int round = 0; round < 1000; ++round) {
      bool any = false;
      for (std::size_t i = 0; i < members_.size(); ++i) {
        for (auto& ev : members_[i].take_events()) record(i, ev);
        members_[i].take_announcements();
        auto box = members_[i].take_outbox();
        if (box.empty()) continue;
        any = true;
        out_.protocol_messages += box.size();
        for (const auto& m : box)
          for (auto& peer : members_) peer.on_message(m, now_);
      }
      if (!any) return;
    }
    throw std::runtime_error("group-formation messages did not settle on the in-memory bus");
  }
  void record(std::size_t i, const groups::GroupEvent& e) {
    using K = groups::GroupEvent::Kind;
    if (e.kind == K::Refused) {
      ++refused_[i];
      refusal_[i] = e.reason;
    }
    // One record per group change: the requester's Committed, the leader's other changes.
    const bool leader_view = !e.members.empty() && e.members.front() == static_cast<msg::AgentId>(i);
    if (e.kind == K::Committed || e.kind == K::Refused || ((e.kind == K::Dissolved || e.kind == K::MemberLost ||
                                                             e.kind == K::Recruited || e.kind == K::Merged) &&
                                                            leader_view)) {
      if (e.kind == K::Committed && !out_.groups.empty()) {
        const auto& last = out_.groups.back();
        if (last.kind == "committed" && last.group_id == e.group_id) return;  // every member reports it
      }
      out_.groups.push_back(GroupRecord{step_, static_cast<msg::AgentId>(i), groups::to_string(e.kind), e.group_id,
                                        e.members, e.n_min, e.reason});
    }
  }

  EpisodeResult& out_;
  std::vector<groups::GroupMember> members_;
  std::vector<std::uint64_t> refused_;
  std::vector<std::string> refusal_;
  std::vector<agent::Membership> memberships_;
  double now_ = 0.0;
  msg::Step step_ = 0;
};

}  // namespace

EpisodeResult run_episode(const scenario::Scenario& s, const EpisodeOptions& opts) {
  const field::World world(s.world, s.seed);
  const mission::Referee referee(s.stop, world.field());
  const int n = s.agents.count;
  const auto N = static_cast<std::size_t>(n);
  std::vector<agent::AgentLogic> agents;
  agents.reserve(N);
  for (int i = 0; i < n; ++i) {
    agents.emplace_back(agent::config_from_scenario(s, static_cast<msg::AgentId>(i)));
    agents.back().set_describe_waits(false);  // only a stall (below) says what it waited for
  }
  const bool peers = agents.front().uses_peers();
  EpisodeResult out;
  if (opts.record_trajectories) out.trajectories.resize(N);
  std::optional<GroupBus> bus;
  if (peers) {
    bus.emplace(agents, out);
    for (std::size_t i = 0; i < N; ++i) {
      std::set<msg::AgentId> live;
      for (int j = 0; j < n; ++j)
        if (static_cast<std::size_t>(j) != i) live.insert(static_cast<msg::AgentId>(j));
      agents[i].set_live_peers(std::move(live));
    }
  }

  // The in-memory bus: readings wait per agent for their delivery step; everything else is
  // delivered to every peer at once.
  // Per agent, ordered by (deliver_step, step), equal keys in arrival order (a sorted vector:
  // it holds a reading or two, and keeps its storage from step to step).
  std::vector<std::vector<msg::Reading>> inbox(N);
  const auto key = [](const msg::Reading& r) { return std::make_pair(r.deliver_step, r.step); };
  std::vector<msg::Pose> poses(N);

  const auto publish_pose = [&](std::size_t i, msg::Pose p) {
    if (bus) p.group_id = bus->group_id(i);
    poses[i] = p;
    if (opts.record_trajectories) out.trajectories[i].push_back(p.position);
    if (peers) {
      for (std::size_t j = 0; j < N; ++j)
        if (j != i) agents[j].on_peer_pose(p);
      bus->on_pose(p);
    }
    const field::Answer a = world.answer(p, static_cast<double>(p.step) * s.clock.dt);
    ++out.readings;
    if (a.dropped) { ++out.dropped; return; }
    msg::Reading r = a.reading;
    r.incarnation = p.incarnation;
    auto& box = inbox[i];
    box.insert(std::upper_bound(box.begin(), box.end(), r, [&](const msg::Reading& a, const msg::Reading& b) { return key(a) < key(b); }),
               std::move(r));
  };
  const auto route = [&](std::size_t i, agent::StepOutput& o) {
    bool any = false;
    for (const auto& m : o.measurements) {
      any = true;
      for (std::size_t j = 0; j < N; ++j)
        if (j != i) agents[j].on_peer_measurement(m);
    }
    for (const auto& e : o.estimates) {
      any = true;
      ++out.estimates;
      if (opts.record_estimates) out.estimate_log.push_back(e);
      for (std::size_t j = 0; j < N; ++j)
        if (j != i) agents[j].on_group_estimate(e);
    }
    for (const auto& e : o.events) out.events.push_back(e);
    for (const auto& sw : o.switches) {
      any = true;
      out.switches.push_back(sw);
      for (std::size_t j = 0; j < N; ++j)
        if (j != i) agents[j].on_switch(sw);
    }
    if (o.help) {
      any = true;
      bus->request_help(i, o.help->n_min, o.help->reason, o.help->candidates);
    }
    if (o.dissolve) {
      any = true;
      bus->dissolve(i, "SNR back-switch (Alg. 6.2.1)");
    }
    if (o.merge) {
      any = true;
      bus->request_merge(i, *o.merge);
    }
    return any;
  };
  for (std::size_t i = 0; i < N; ++i) publish_pose(i, agents[i].initial_pose(0.0));

  msg::Step k = 0;
  std::vector<char> done(N);
  std::vector<agent::Progress> progress(N);  // reused: their vectors keep their storage
  for (;;) {
    const mission::Verdict v = referee.judge(k, poses);
    if (v.stop) {
      out.steps = k;
      out.converged = v.converged;
      out.reason = v.reason;
      out.final_distance = v.min_distance;
      break;
    }
    ++k;
    const double t = static_cast<double>(k) * s.clock.dt;
    for (std::size_t i = 0; i < N; ++i) {
      auto& box = inbox[i];
      std::size_t used = 0;
      while (used < box.size() && box[used].deliver_step < k) agents[i].on_reading(box[used++]);
      box.erase(box.begin(), box.begin() + static_cast<std::ptrdiff_t>(used));
    }
    if (!peers) {
      for (std::size_t i = 0; i < N; ++i) publish_pose(i, agents[i].act(k, t).pose);
      continue;
    }
    bus->set_step(k);
    bus->advance_to(t);
    std::fill(done.begin(), done.end(), 0);
    std::size_t remaining = N;
    const double wait_started = bus->now();
    while (remaining > 0) {
      bool progressed = false;
      for (std::size_t i = 0; i < N; ++i) {
        if (done[i]) continue;
        agents[i].on_membership(bus->membership(i));
        agent::Progress& pr = progress[i];
        agents[i].advance(k, t, false, pr);
        progressed |= route(i, pr.out);
        if (pr.done) {
          done[i] = 1;
          --remaining;
          progressed = true;
          publish_pose(i, pr.out.pose);
        }
      }
      if (remaining == 0 || progressed) continue;
      bus->slice();  // nobody can move: let the protocol run
      if (bus->now() - wait_started > opts.stall_timeout_s) {
        // Ask the first waiting agent again, in words (the step is idempotent while waiting).
        std::string waiting;
        for (std::size_t i = 0; i < N && waiting.empty(); ++i)
          if (!done[i]) {
            agents[i].set_describe_waits(true);
            agents[i].advance(k, t, false, progress[i]);
            waiting = "agent " + std::to_string(i) + " waits for " + progress[i].waiting_for;
          }
        throw std::runtime_error("the swarm stalled at step " + std::to_string(k) + ": " + waiting);
      }
    }
  }
  out.final_poses = poses;
  return out;
}

std::vector<msg::Step> cooperation_steps(const EpisodeResult& r) {
  std::vector<msg::Step> v;
  for (const auto& s : r.switches)
    if (s.from == msg::Mode::Individual && s.to == msg::Mode::Cooperative && (v.empty() || v.back() != s.step))
      v.push_back(s.step);
  return v;
}

std::vector<msg::Step> back_switch_steps(const EpisodeResult& r) {
  std::vector<msg::Step> v;
  for (const auto& s : r.switches)
    if (s.from == msg::Mode::Cooperative && s.to == msg::Mode::Individual && (v.empty() || v.back() != s.step))
      v.push_back(s.step);
  return v;
}

}  // namespace swarm::sim
