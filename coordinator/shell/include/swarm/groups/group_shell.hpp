#pragma once
// GroupShell: the wiring of one pure GroupMember (swarm_groups) to DDS, shared by swarm-agent
// (which embeds it) and swarm-coordinator (which runs it for an agent whose own process cannot).
// No protocol logic here: every GroupMessage sample goes to on_message, every Pose to on_pose, a
// Pose instance that is no longer alive to on_peer_lost; poll() ticks the member and publishes
// its outbox (swarm/group/msg) and announcements (swarm/group/state), logs its events and keeps
// the counts for the process's report. docs/GROUP_FORMATION.md, "Over DDS".
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/topics.hpp"
#include "swarm/groups/group_member.hpp"
#include "swarm/groups/presence.hpp"

namespace swarm::groups {

// "STEP:NMIN" (the --request-help flag of swarm-agent and swarm-coordinator). Throws
// std::invalid_argument on anything else.
struct ScriptedRequest {
  msg::Step step = 0;
  std::uint32_t n_min = 0;
};
ScriptedRequest parse_scripted_request(const std::string& text);
// The same as a CLI11 check: "" if `text` parses, else the reason.
std::string check_scripted_request(const std::string& text);

class GroupShell {
 public:
  using EventSink = std::function<void(const GroupEvent&)>;
  // Where the shell's pose samples come from: a Pose reader of its own, or the caller, which
  // already reads every pose (an agent) and hands each sample to on_pose_sample. One reader per
  // process instead of two halves the pose topic's matches, which in a run of a hundred agent
  // processes is discovery work that every process does with every other.
  enum class Poses { OwnReader, FedByCaller };
  // Whether the shell republishes its agent's pose on swarm/presence (dds::PresenceTopic, when:
  // PresenceSchedule), for peers that read presence instead of every step's pose: its own poses
  // (on_own_pose) and, with Poses::OwnReader, those of its agent that its reader takes (the
  // coordinator of an agent that publishes only swarm/pose).
  enum class Presence { Publish, None };
  // Creates the GroupMessage reader/writer, the GroupState writer, (OwnReader) a Pose reader and
  // (Publish) a presence writer on `p`.
  GroupShell(dds::Participant& p, msg::AgentId self, Config cfg, std::shared_ptr<spdlog::logger> log,
             Poses poses = Poses::OwnReader, Presence presence = Presence::Publish);

  // Attach the shell's readers, so that protocol traffic wakes the caller's loop.
  void attach(dds::WaitSet& ws);
  // Called for every group event after it is logged (e.g. to publish it as a swarm Event).
  void on_event(EventSink sink) { sink_ = std::move(sink); }

  // Feed every pending sample, tick (at most every tick_period_s unless a sample came in),
  // publish what came out. Call at least every 50 ms with the wall clock (runtime::wall_seconds).
  void poll(double now_s, msg::Step step);
  // Our own pose, without waiting for its DDS echo (the shell still gets the echo); with
  // Presence::Publish, also published as presence when it is due.
  void on_own_pose(const msg::Pose& p, double now_s);
  // Poses::FedByCaller: every sample of the pose (or presence) topic the caller reads, our own
  // echo and not-alive notices included.
  void on_pose_sample(const dds::Sample<msg::Pose>& s, double now_s);
  // Scripted or strategy-driven request for help; the outcome is logged and kept for the report.
  void request_help(std::uint32_t n_min, double now_s, std::string reason, std::vector<msg::AgentId> preferred = {});
  void dissolve(double now_s, const std::string& reason);
  // Propose to merge our group with another (GroupMember::request_merge: only a leader may).
  void request_merge(msg::GroupId other_group, msg::AgentId other_leader, double now_s, std::string reason);
  void leave(double now_s, const std::string& reason);

  // Pose.group_id to publish: our group, 0 when not in one.
  msg::GroupId group_id() const;
  const GroupMember& member() const { return member_; }

  // {"swarm/group/msg": {written, received, sent_by_kind, received_by_kind},
  //  "swarm/group/state": {written}, "swarm/presence": {written}} for the report's "topics".
  nlohmann::json topics_report() const;
  // The report's "groups" section: requests (with request-to-commit latency), events, role.
  nlohmann::json groups_report(double now_s) const;
  std::uint64_t messages_written() const { return msg_writer_.written(); }
  // The group-message writer (a volatile topic: whose readers it has matched is the caller's
  // start-up gate, dds::matched_reader_identities).
  dds_entity_t message_writer() const { return msg_writer_.get(); }
  // Disposes our own instance of swarm/group/msg: a sample with our key and no message, which every
  // reader skips and nothing counts, but which each reader acknowledges only once it is in step
  // with our writer (the agent's start-up gate, AgentShell::wait_for_readers_in_step).
  void prime_message_writer();
  // Group-message readers our writer has matched.
  std::uint32_t message_readers() const { return msg_writer_.matched_readers(); }
  // Group-message writers our reader has matched (every agent's group shell, ours included).
  std::uint32_t matched_writers() const { return msg_reader_.matched_writers(); }
  std::uint64_t messages_received() const { return received_; }

 private:
  void flush(double now_s);
  void publish_presence(const msg::Pose& p, double now_s);

  GroupMember member_;
  std::shared_ptr<spdlog::logger> log_;
  EventSink sink_;
  dds::Reader<msg::GroupMessage> msg_reader_;
  dds::Writer<msg::GroupMessage> msg_writer_;
  dds::Writer<msg::GroupState> state_writer_;
  std::optional<dds::Reader<msg::Pose>> poses_;
  std::optional<dds::Writer<msg::Pose, dds::PresenceTopic>> presence_writer_;
  PresenceSchedule presence_;
  msg::AgentId self_;
  double last_tick_ = -1e300;
  bool fed_since_tick_ = false;  // a pose came in since the last poll
  std::uint64_t received_ = 0;
  std::map<std::string, std::uint64_t> sent_by_kind_, received_by_kind_;

  struct RequestRecord {
    double at_s = 0.0;
    msg::Step step = 0;
    std::uint32_t n_min = 0;
    std::string reason;
    std::optional<GroupEvent> outcome;
    std::uint64_t sent_at_request = 0;  // our messages sent before the request
  };
  std::vector<RequestRecord> requests_;
  std::vector<nlohmann::json> events_;  // bounded history for the report
  std::map<std::string, std::uint64_t> event_counts_;
};

}  // namespace swarm::groups
