#pragma once
// A deterministic simulated network for GroupMember: seeded loss, duplication, delay (hence
// reordering), crash and restart of any agent, pauses. One global clock advanced in fixed steps.
// Used by the protocol tests; reusable by anything that wants to run the protocol without DDS.
// Everything is a function of the seed and the calls made, so a failing schedule replays.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/random.hpp"
#include "swarm/groups/group_member.hpp"

namespace swarm::groups {

struct NetConfig {
  double loss = 0.0;       // probability that one (message, recipient) copy is lost
  double duplicate = 0.0;  // probability that a delivered copy is delivered twice
  double delay_min_s = 0.0005;
  double delay_max_s = 0.01;  // delays uniform in [min, max]: copies overtake each other
  // Each agent's clock is off the true time by a fixed offset uniform in [-skew/2, skew/2]
  // (drawn at construction). Safety needs skew < Config::clock_margin_s.
  double clock_skew_s = 0.0;
};

// One call of request_help and how it ended.
struct RequestRecord {
  msg::AgentId agent = 0;
  std::uint32_t incarnation = 0;
  std::uint32_t n_min = 0;
  double time_s = 0.0;
  bool ended = false;
  bool committed = false;
  double end_time_s = 0.0;
  std::string reason;
  std::vector<msg::AgentId> members;
  bool requester_crashed = false;  // crashed before the request ended: no outcome expected
};

struct AgentEvent {
  msg::AgentId agent = 0;
  GroupEvent event;
};

class SimNet {
 public:
  // Agents get ids 1..positions.size().
  SimNet(std::uint64_t seed, Config cfg, std::vector<Vec3> positions, NetConfig net, double dt_s = 0.02);

  std::size_t size() const { return slots_.size(); }
  double now() const { return now_; }
  double dt() const { return dt_; }
  void set_net(NetConfig net) { net_ = net; }
  const NetConfig& net() const { return net_; }

  // Agent state.
  bool running(msg::AgentId a) const;  // alive and not paused
  bool crashed(msg::AgentId a) const;
  bool paused(msg::AgentId a) const;
  const GroupMember* agent(msg::AgentId a) const;  // nullptr while crashed
  std::uint32_t incarnation(msg::AgentId a) const;
  const Vec3& position(msg::AgentId a) const;

  // Faults and commands (take effect now; every one is an "event" checked by the hook).
  void crash(msg::AgentId a);
  void restart(msg::AgentId a);
  void pause(msg::AgentId a);
  void resume(msg::AgentId a);
  void request_help(msg::AgentId a, std::uint32_t n_min, const std::string& reason = "help",
                    std::vector<msg::AgentId> preferred = {});
  void dissolve(msg::AgentId a, const std::string& reason = "switch back");
  void leave(msg::AgentId a, const std::string& reason = "leave");
  void request_merge(msg::AgentId a, msg::GroupId other_group, msg::AgentId other_leader);
  // The transport's liveliness report about `dead`, given to every running agent.
  void report_lost(msg::AgentId dead);

  // Advance the clock by one step: poses (every pose_period_s), ticks, deliveries.
  void step();
  void run_for(double seconds);
  double pose_period_s = 0.1;

  // Called after every event (delivery, tick, command) with a short description.
  std::function<void(const std::string&)> after_event;
  // Optional trace of everything (for replaying a failing seed).
  bool trace_enabled = false;
  std::vector<std::string> trace;

  // Records.
  const std::vector<RequestRecord>& requests() const { return requests_; }
  const std::vector<AgentEvent>& events() const { return events_; }
  const std::vector<msg::GroupState>& announcements() const { return announcements_; }
  // (agent, group) pairs for which the agent ever sent a grant (Accept, Heartbeat, Commit).
  bool ever_granted(msg::AgentId a, msg::GroupId g) const { return granted_.count({a, g}) > 0; }
  std::uint64_t messages_sent() const { return sent_; }
  std::uint64_t messages_sent(msg::GroupMsgKind k) const {
    return sent_by_kind_[static_cast<std::size_t>(k) % sent_by_kind_.size()];
  }
  std::uint64_t copies_delivered() const { return delivered_; }
  std::uint64_t copies_lost() const { return lost_; }
  double paused_time(msg::AgentId a, double from, double to) const;

  // SAFETY, checked at the current time: empty if all hold, else a description.
  //  1. exclusivity: each agent is counted in at most one group (by any live or paused agent,
  //     leases evaluated now), and that group is its own group or reservation if it has one;
  //  2. acceptance: an agent counted in group G sent a grant for G (accepted it);
  //  3. roles: a Member is in its own view, a Reserved agent has no group.
  std::string safety_violation() const;
  // Agreement after quiescence: running members of one group hold the same view, every member
  // of it is a running member of it, and no agent is still Reserved or Requesting.
  std::string convergence_violation() const;

 private:
  struct Slot {
    msg::AgentId id = 0;
    Vec3 position = Vec3::Zero();
    std::uint32_t incarnation = 0;
    std::unique_ptr<GroupMember> member;  // null while crashed
    bool paused = false;
    double last_pose = -1e300;
    double clock_offset = 0.0;                      // this agent's clock = true time + offset
    std::vector<msg::GroupMessage> held;            // delivered while paused
    std::vector<std::pair<double, double>> pauses;  // [from, to)
  };
  struct InFlight {
    double at = 0.0;
    std::uint64_t order = 0;
    msg::AgentId to = 0;
    msg::GroupMessage m;
    bool operator>(const InFlight& o) const { return at != o.at ? at > o.at : order > o.order; }
  };

  Slot& slot(msg::AgentId a) { return slots_.at(a - 1); }
  const Slot& slot(msg::AgentId a) const { return slots_.at(a - 1); }
  void collect(Slot& s);
  void deliver(Slot& s, const msg::GroupMessage& m);
  void note(const std::string& what);  // trace + safety hook
  void log(const std::string& what);   // trace only
  msg::Pose pose_of(const Slot& s) const;
  double local(const Slot& s) const { return now_ + s.clock_offset; }

  Config cfg_;
  NetConfig net_;
  Rng rng_;
  double dt_;
  double now_ = 0.0;
  std::vector<Slot> slots_;
  std::vector<InFlight> queue_;  // min-heap on (at, order)
  std::uint64_t order_ = 0;
  std::vector<RequestRecord> requests_;
  std::vector<AgentEvent> events_;
  std::vector<msg::GroupState> announcements_;
  std::set<std::pair<msg::AgentId, msg::GroupId>> granted_;
  std::uint64_t sent_ = 0, delivered_ = 0, lost_ = 0;
  std::array<std::uint64_t, 9> sent_by_kind_{};
  mutable std::vector<msg::GroupId> scratch_first_, scratch_second_;
};

}  // namespace swarm::groups
