#pragma once
// AgentShell::Endpoints: the agent's DDS endpoints (its participant, its writers and readers, the
// group service), shared by agent_shell.cpp (the step loop, the port, the stop) and
// agent_startup.cpp (the start-up gates before the first pose and after it).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "swarm/agent/agent_shell.hpp"
#include "swarm/agent/membership.hpp"
#include "swarm/dds/listener.hpp"
#include "swarm/dds/topics.hpp"

namespace swarm::agent {

// Peers' poses: every step's (swarm/pose) for a strategy that uses its peers; otherwise only
// their presence (swarm/presence, a few times a second), which is all the group service needs
// to pick candidates. A gradient agent of a 128-agent run does not take 127 poses a step. In a
// pack, one reader per process (dds::Sharing::pack).
class PeerPoses {
 public:
  PeerPoses(dds::Participant& p, bool every_step) {
    if (every_step)
      every_step_.emplace(p, std::string{}, dds::History::Topic, dds::Sharing::pack);
    else
      presence_.emplace(p, std::string{}, dds::History::Topic, dds::Sharing::pack);
  }
  // Every step's poses wake the caller (a step waits on them). Presence does not: it is taken
  // with the step's inputs and whenever the loop wakes anyway (at least every 25 ms), which is
  // soon enough for what reads it (a candidate's position, stale after 1 s). Each presence
  // sample woke every agent's thread before: at 1,000 agents, 2,000 samples a second to each of
  // 1,000 threads (README "Performance" (h)).
  template <typename To>  // a dds::WaitSet or a dds::DataListener
  void attach(To& to) {
    if (every_step_) to.attach(*every_step_);
  }
  std::vector<dds::Sample<msg::Pose>> take() { return every_step_ ? every_step_->take() : presence_->take(); }
  std::uint64_t received() const { return every_step_ ? every_step_->received() : presence_->received(); }
  std::uint32_t matched_writers() const {
    return every_step_ ? every_step_->matched_writers() : presence_->matched_writers();
  }
  const char* topic() const { return every_step_ ? dds::Topic<msg::Pose>::name : dds::PresenceTopic::name; }

 private:
  std::optional<dds::Reader<msg::Pose>> every_step_;
  std::optional<dds::Reader<msg::Pose, dds::PresenceTopic>> presence_;
};

// Reading peers' measurements, group estimates and switches only a strategy that uses peers does
// (not gradient): an endpoint that is never used still costs discovery with every process of the
// run (SEDP, a match per peer, memory), which is what a run of a hundred processes runs short of.
// In a pack, the peers' readers are the pack's (dds::Sharing::pack), except the measurements':
// the start-up gate counts the agents whose measurement readers our writer has matched
// (wait_for_peers), by the identity each reader announces.
struct CoopEndpoints {
  explicit CoopEndpoints(dds::Participant& p)
      : measurements(p),
        estimates(p, std::string{}, dds::History::Topic, dds::Sharing::pack),
        switches(p, std::string{}, dds::History::Topic, dds::Sharing::pack),
        estimate_writer(p),
        switch_writer(p) {}
  dds::Reader<msg::Measurement> measurements;
  dds::Reader<msg::GroupEstimate> estimates;
  dds::Reader<msg::SwitchRequest> switches;
  dds::Writer<msg::GroupEstimate> estimate_writer;
  dds::Writer<msg::SwitchRequest> switch_writer;
};
// The agent's participant: its own, or (pack mode) a view of its process's that speaks for it.
dds::Participant participant_of(const scenario::Scenario& sc, const AgentShellOptions& o);

struct AgentShell::Endpoints {
  Endpoints(const scenario::Scenario& sc, const AgentShellOptions& o, const AgentConfig& cfg, bool peers,
            std::shared_ptr<spdlog::logger> log)
      : participant(participant_of(sc, o)),
        pose_writer(participant),
        events(participant),
        report(participant),
        readings(participant, dds::agent_partition(o.id)),
        clock(participant),
        peer_poses(participant, peers),
        measurement_writer(participant),
        gates(std::in_place, participant),
        loop_waitset(participant),
        groups(participant, o.id, group_config(cfg, sc.clock.lockstep), std::move(log),
               groups::GroupShell::Poses::FedByCaller,
               peers ? groups::GroupShell::Presence::None : groups::GroupShell::Presence::Publish) {
    if (peers) coop.emplace(participant);
    gates->attach(readings);
    gates->attach(clock);
    attach_peer_inputs(*gates);
    groups.attach(*gates);
    attach_peer_inputs(loop_waitset);
    groups.attach(loop_waitset);
  }
  // The world's samples (readings, clock) go to the step loop's listener; the peers' stay on its
  // wait set. Cyclone delivers a sample of a writer of this process to its readers in the
  // writer's thread, and holds a second sample for a reader whose listener is running until the
  // callback returns: a step acted from a callback on a peers' reader writes our own pose (or
  // measurement, estimate, switch) to that reader, and would wait for itself (or, in a pack,
  // for a neighbour doing the same). The world is never in this process.
  template <typename To>
  void attach_peer_inputs(To& to) {
    peer_poses.attach(to);
    if (coop) {
      to.attach(coop->measurements);
      to.attach(coop->estimates);
      to.attach(coop->switches);
    }
  }
  dds::Participant participant;
  dds::Writer<msg::Pose> pose_writer;
  dds::Writer<msg::Event> events;
  dds::Writer<msg::PublisherReport> report;
  dds::Reader<msg::Reading> readings;
  dds::Reader<msg::Clock> clock;
  PeerPoses peer_poses;
  // Every agent publishes its readings as measurements (the recording's field samples).
  dds::Writer<msg::Measurement> measurement_writer;
  std::optional<CoopEndpoints> coop;
  // The start-up gates wait on every reader (agent_startup.cpp); the step loop takes the world's
  // samples in `listener` and waits on the peers' and the group service's readers.
  std::optional<dds::WaitSet> gates;
  dds::WaitSet loop_waitset;
  groups::GroupShell groups;
  std::optional<dds::DataListener> listener;  // (last: it goes first, before the readers)
  std::uint64_t readings_rejected = 0;
};

}  // namespace swarm::agent
