#include "swarm/sim/simulation.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include <deque>
#include <random>

#include "swarm/agent/from_scenario.hpp"
#include "swarm/agent/membership.hpp"
#include "swarm/driver/agent_driver.hpp"
#include "swarm/driver/world_driver.hpp"
#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"

namespace swarm::sim {
namespace {

// The group-formation protocol of every agent on one in-memory bus with a virtual clock.
class GroupBus {
 public:
  // defer: the requests' messages wait for the next flush() (the end of a round) instead of going
  // out at once, as the protocol's topic and the data topics are apart over DDS.
  GroupBus(const std::vector<driver::AgentDriver>& agents, EpisodeResult& out, bool defer) : out_(out), defer_(defer) {
    const auto n = static_cast<int>(agents.size());
    for (int i = 0; i < n; ++i)  // the in-process run is lock-step
      members_.emplace_back(static_cast<msg::AgentId>(i),
                            agent::group_config(agents[static_cast<std::size_t>(i)].logic().config(), true));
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
  void request_help(std::size_t i, std::uint32_t n_min, const std::string& reason,
                    std::vector<msg::AgentId> preferred) {
    members_[i].request_help(n_min, now_, reason, std::move(preferred));
    if (!defer_) flush();
  }
  void dissolve(std::size_t i, const std::string& reason) {
    members_[i].dissolve(now_, reason);
    if (!defer_) flush();
  }
  void request_merge(std::size_t i, const agent::MergeRequest& m) {
    members_[i].request_merge(m.other_group, m.other_leader, now_, m.reason);
    if (!defer_) flush();
  }
  const agent::Membership& membership(std::size_t i) {
    agent::assign_membership(memberships_[i], members_[i], refused_[i], refusal_[i]);
    return memberships_[i];
  }
  msg::GroupId group_id(std::size_t i) const {
    const groups::GroupView* g = members_[i].group_view();  // (members only)
    return g ? g->group_id : 0;
  }
  // Deliver every outbox at once, in id order, until the bus is quiet. True if anything was sent.
  bool flush() {
    bool sent = false;
    for (int round = 0; round < 1000; ++round) {
      bool any = false;
      for (std::size_t i = 0; i < members_.size(); ++i) {
        for (auto& ev : members_[i].take_events()) record(i, ev);
        members_[i].take_announcements();
        auto box = members_[i].take_outbox();
        if (box.empty()) continue;
        any = sent = true;
        out_.protocol_messages += box.size();
        for (const auto& m : box)
          for (auto& peer : members_) peer.on_message(m, now_);
      }
      if (!any) return sent;
    }
    throw std::runtime_error("group-formation messages did not settle on the in-memory bus");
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
  void record(std::size_t i, const groups::GroupEvent& e) {
    using K = groups::GroupEvent::Kind;
    if (e.kind == K::Refused) {
      ++refused_[i];
      refusal_[i] = e.reason;
    }
    // One record per group change: the requester's Committed, the leader's other changes.
    const bool leader_view = !e.members.empty() && e.members.front() == static_cast<msg::AgentId>(i);
    if (e.kind == K::Committed || e.kind == K::Refused ||
        ((e.kind == K::Dissolved || e.kind == K::MemberLost || e.kind == K::Recruited || e.kind == K::Merged) &&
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
  bool defer_ = false;
  std::vector<groups::GroupMember> members_;
  std::vector<std::uint64_t> refused_;
  std::vector<std::string> refusal_;
  std::vector<agent::Membership> memberships_;
  double now_ = 0.0;
  msg::Step step_ = 0;
};

}  // namespace

namespace {

// One agent's port on the in-memory bus: what it publishes reaches every peer's driver at once
// (and the world, the protocol and the episode's record); its group-formation service is its
// GroupMember on the bus.
class Swarm;

class BusAgentPort final : public driver::AgentPort {
 public:
  BusAgentPort(Swarm& swarm, std::size_t i) : swarm_(swarm), i_(i) {}
  void publish_pose(const msg::Pose& p) override;
  void publish_measurement(const msg::Measurement& m) override;
  void publish_estimate(const msg::GroupEstimate& e) override;
  void publish_switch(const msg::SwitchRequest& s) override;
  void publish_event(const msg::Event& e) override;
  void request_help(const agent::HelpRequest& h) override;
  void dissolve(const std::string& reason) override;
  void request_merge(const agent::MergeRequest& m) override;
  const agent::Membership& membership() override;
  msg::GroupId group_id() override;

 private:
  Swarm& swarm_;
  std::size_t i_;
};

// The whole swarm on the bus: the world's driver, one driver per agent, the protocol.
class Swarm final : public driver::WorldPort {
 public:
  Swarm(const scenario::Scenario& s, const EpisodeOptions& opts, EpisodeResult& out)
      : s_(s),
        opts_(opts),
        out_(out),
        world_(s.world, s.seed),
        referee_(s.stop, world_.field()),
        world_driver_(world_, referee_, {s.agents.count, true, s.clock.dt, s.clock.step_timeout_s, {}}, *this) {
    const auto n = static_cast<std::size_t>(s.agents.count);
    drivers_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      ports_.emplace_back(*this, i);
      drivers_.emplace_back(agent::config_from_scenario(s, static_cast<msg::AgentId>(i)),
                            driver::AgentDriverConfig{true, s.clock.dt, s.clock.step_timeout_s}, ports_.back());
      drivers_.back().logic().set_describe_waits(false);  // only a stall (below) says what it waited for
    }
    peers_ = drivers_.front().logic().uses_peers();
    if (peers_) bus_.emplace(drivers_, out_, opts.delivery_seed != 0);
    if (opts.record_trajectories) out_.trajectories.resize(n);
    poses_.resize(n);
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = i;
    if (opts.delivery_seed != 0) rng_.seed(opts.delivery_seed);
  }

  void run() {
    for (auto& d : drivers_) d.start(0.0);
    world_driver_.begin(now());
    bool interrupted = false;
    for (;;) {
      if ((interrupted = stop_requested())) break;
      world_driver_.poll(now());
      if (world_driver_.stopped()) break;
      const msg::Step k = world_driver_.step();
      step_ = k;
      if (bus_) {
        bus_->set_step(k);
        bus_->advance_to(static_cast<double>(k) * s_.clock.dt);
      }
      const double wait_started = now();
      for (;;) {
        if ((interrupted = stop_requested())) break;
        if (opts_.delivery_seed != 0) std::shuffle(order_.begin(), order_.end(), rng_);
        bool progressed = false;
        for (const std::size_t i : order_) progressed = drivers_[i].poll(now()) || progressed;
        if (bus_ && opts_.delivery_seed != 0) progressed = bus_->flush() || progressed;
        if (all_acted(k)) break;
        if (progressed) continue;
        if (!bus_) throw std::runtime_error("an agent did not act at step " + std::to_string(k));
        bus_->slice();  // nobody can move: let the protocol (and the forced-step timer) run
        if (now() - wait_started > opts_.stall_timeout_s) stalled(k);
      }
    }
    const mission::Verdict v = world_driver_.judge_now();
    out_.steps = world_driver_.step();
    out_.converged = !interrupted && !world_driver_.failed() && v.converged;
    out_.reason = interrupted ? "interrupted" : world_driver_.stop_reason();
    out_.final_distance = v.min_distance;
    out_.final_poses = poses_;
    for (const auto& d : drivers_) out_.forced_steps += d.forced_steps();
  }

  // ---- driver::WorldPort ----
  void publish_clock(const msg::Clock& c) override {
    for (auto& d : drivers_) d.on_clock(c.step, c.stop, c.reason, c.live_agents);
  }
  void send_reading(const msg::Reading& r, double) override {
    ++out_.readings;
    if (r.dropped) ++out_.dropped;
    drivers_[r.agent_id].on_reading(r);
    world_driver_.reading_sent(r);
  }
  void publish_target(const msg::TargetState& t) override {
    if (opts_.record_mission) out_.targets.push_back(t);
  }
  void publish_event(const msg::Event& e) override { out_.events.push_back(e); }
  double world_time_s() override { return static_cast<double>(step_) * s_.clock.dt; }

  // ---- what the agents' ports do ----
  void agent_pose(std::size_t i, const msg::Pose& p) {
    poses_[i] = p;
    if (opts_.record_trajectories) out_.trajectories[i].push_back(p.position);
    if (peers_) {
      for (std::size_t j = 0; j < drivers_.size(); ++j)
        if (j != i) drivers_[j].on_peer_pose(p);
      bus_->on_pose(p);
    }
    world_driver_.on_pose(p, now());
  }
  void agent_measurement(std::size_t i, const msg::Measurement& m) {
    if (!peers_) return;
    for (std::size_t j = 0; j < drivers_.size(); ++j)
      if (j != i) drivers_[j].on_peer_measurement(m);
  }
  void agent_estimate(std::size_t i, const msg::GroupEstimate& e) {
    ++out_.estimates;
    if (opts_.record_mission) out_.estimate_log.push_back(e);
    for (std::size_t j = 0; j < drivers_.size(); ++j)
      if (j != i) drivers_[j].on_group_estimate(e);
  }
  void agent_switch(std::size_t i, const msg::SwitchRequest& s) {
    out_.switches.push_back(s);
    for (std::size_t j = 0; j < drivers_.size(); ++j)
      if (j != i) drivers_[j].on_switch(s);
  }
  void agent_event(const msg::Event& e) { out_.events.push_back(e); }
  GroupBus* bus() { return bus_ ? &*bus_ : nullptr; }
  const agent::Membership& free_membership() const { return free_; }

 private:
  double now() const { return bus_ ? bus_->now() : static_cast<double>(step_) * s_.clock.dt; }
  bool stop_requested() const { return opts_.stop_requested && opts_.stop_requested(); }
  bool all_acted(msg::Step k) const {
    for (const auto& d : drivers_)
      if (d.acted() < k) return false;
    return true;
  }
  [[noreturn]] void stalled(msg::Step k) {
    // Ask the first waiting agent again, in words (the step is idempotent while waiting).
    for (std::size_t i = 0; i < drivers_.size(); ++i)
      if (drivers_[i].acted() < k) {
        drivers_[i].logic().set_describe_waits(true);
        drivers_[i].poll(now());
        throw std::runtime_error("the swarm stalled at step " + std::to_string(k) + ": agent " + std::to_string(i) +
                                 " waits for " + drivers_[i].waiting_for());
      }
    throw std::runtime_error("the swarm stalled at step " + std::to_string(k));
  }

  const scenario::Scenario& s_;
  const EpisodeOptions& opts_;
  EpisodeResult& out_;
  field::World world_;
  mission::Referee referee_;
  driver::WorldDriver world_driver_;
  std::deque<BusAgentPort> ports_;  // stable addresses: each driver holds its port
  std::vector<driver::AgentDriver> drivers_;
  std::optional<GroupBus> bus_;
  bool peers_ = false;
  std::vector<msg::Pose> poses_;
  std::vector<std::size_t> order_;
  std::mt19937_64 rng_;
  msg::Step step_ = 0;
  agent::Membership free_;
};

void BusAgentPort::publish_pose(const msg::Pose& p) { swarm_.agent_pose(i_, p); }
void BusAgentPort::publish_measurement(const msg::Measurement& m) { swarm_.agent_measurement(i_, m); }
void BusAgentPort::publish_estimate(const msg::GroupEstimate& e) { swarm_.agent_estimate(i_, e); }
void BusAgentPort::publish_switch(const msg::SwitchRequest& s) { swarm_.agent_switch(i_, s); }
void BusAgentPort::publish_event(const msg::Event& e) { swarm_.agent_event(e); }
void BusAgentPort::request_help(const agent::HelpRequest& h) {
  if (GroupBus* b = swarm_.bus()) b->request_help(i_, h.n_min, h.reason, h.candidates);
}
void BusAgentPort::dissolve(const std::string& reason) {
  if (GroupBus* b = swarm_.bus()) b->dissolve(i_, reason);
}
void BusAgentPort::request_merge(const agent::MergeRequest& m) {
  if (GroupBus* b = swarm_.bus()) b->request_merge(i_, m);
}
const agent::Membership& BusAgentPort::membership() {
  GroupBus* b = swarm_.bus();
  return b ? b->membership(i_) : swarm_.free_membership();
}
msg::GroupId BusAgentPort::group_id() {
  GroupBus* b = swarm_.bus();
  return b ? b->group_id(i_) : 0;
}

}  // namespace

EpisodeResult run_episode(const scenario::Scenario& s, const EpisodeOptions& opts) {
  EpisodeResult out;
  Swarm swarm(s, opts, out);
  swarm.run();
  return out;
}

namespace {
// The distinct steps of the switches from `from` to `to` (any from: nullopt), in order.
std::vector<msg::Step> switch_steps(const EpisodeResult& r, std::optional<msg::Mode> from,
                                    std::optional<msg::Mode> to) {
  std::vector<msg::Step> v;
  for (const auto& s : r.switches)
    if ((!from || s.from == *from) && (!to || s.to == *to)) v.push_back(s.step);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}
}  // namespace

std::vector<msg::Step> cooperation_steps(const EpisodeResult& r) {
  return switch_steps(r, msg::Mode::Individual, msg::Mode::Cooperative);
}

std::vector<msg::Step> back_switch_steps(const EpisodeResult& r) {
  return switch_steps(r, msg::Mode::Cooperative, msg::Mode::Individual);
}

}  // namespace swarm::sim
