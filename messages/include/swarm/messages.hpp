#pragma once
// C++ mirrors of the topics in idl/swarm.idl (same names, same fields). The pure libraries use
// these; swarm_dds converts them to the generated C types.
#include <cstdint>
#include <string>
#include <vector>

#include "swarm/core/types.hpp"

namespace swarm::msg {

enum class Mode : std::int32_t {
  Starting = 0,
  Individual,
  Cooperative,
  GradientFree,
  Tracking,
  LevelSurface,
  Stopped,
  Requesting,  // asked for help at this step; individual until the request ends
};
const char* to_string(Mode m);

using AgentId = std::uint32_t;
using GroupId = std::uint64_t;
using Step = std::uint64_t;

struct Pose {
  AgentId agent_id = 0;
  std::uint32_t incarnation = 0;
  Step step = 0;
  double time_s = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double heading = 0.0;
  Mode mode = Mode::Starting;
  GroupId group_id = 0;
};

struct Reading {
  AgentId agent_id = 0;
  std::uint32_t incarnation = 0;
  Step step = 0;
  Step deliver_step = 0;
  Vec3 position = Vec3::Zero();
  double value = 0.0;
  std::vector<double> bearings;
  double taken_time_s = 0.0;
  double delivered_time_s = 0.0;
  double latency_ms = 0.0;
  bool dropped = false;
};

struct Measurement {
  AgentId agent_id = 0;
  Step step = 0;
  Vec3 position = Vec3::Zero();
  double value = 0.0;
  double noise_variance = 0.0;
  GroupId group_id = 0;
  std::vector<double> bearings;
  bool missing = false;  // cooperative step: the reading of `step` did not arrive
};

struct Clock {
  std::uint32_t world_id = 0;
  Step step = 0;
  double time_s = 0.0;
  double dt = 0.0;
  std::uint32_t live_agents = 0;
  bool lockstep = true;
  bool stop = false;
  std::string reason;
};

enum class GroupMsgKind : std::int32_t {
  Request = 0,
  Accept,
  Refuse,
  Commit,
  Abort,
  Leave,
  Heartbeat,
  Dissolve,
  Merge,
};
const char* to_string(GroupMsgKind k);

struct GroupMessage {
  AgentId sender = 0;
  std::uint64_t seq = 0;
  GroupMsgKind kind = GroupMsgKind::Request;
  std::uint64_t request_id = 0;
  GroupId group_id = 0;
  std::uint32_t epoch = 0;
  std::vector<AgentId> recipients;  // empty = everyone
  std::vector<AgentId> members;
  std::uint32_t n_min = 0;
  Step step = 0;
  double time_s = 0.0;
  std::string reason;
};

struct GroupState {
  GroupId group_id = 0;
  std::uint32_t epoch = 0;
  std::vector<AgentId> members;
  AgentId estimator_id = 0;
  std::uint32_t n_min = 0;
  Step formed_step = 0;
  Step step = 0;
  bool dissolved = false;
  std::string change;
  std::string reason;
};

struct FormationTarget {
  AgentId agent_id = 0;
  Vec3 position = Vec3::Zero();
};

struct GroupEstimate {
  GroupId group_id = 0;
  Step step = 0;
  AgentId estimator_id = 0;
  std::uint32_t epoch = 0;
  Vec3 center = Vec3::Zero();
  double value = 0.0;
  Vec3 gradient = Vec3::Zero();
  std::vector<double> state;
  std::vector<double> covariance;
  std::vector<double> hessian;
  std::vector<FormationTarget> targets;
  double snr = 0.0;
  std::string filter;
  bool dissolve = false;  // the SNR back-switch fired at `step`
};

struct SwitchRequest {
  AgentId agent_id = 0;
  Step step = 0;
  Mode from = Mode::Individual;
  Mode to = Mode::Cooperative;
  std::uint32_t n_min = 0;
  Vec3 position = Vec3::Zero();
  std::string reason;
};

struct Event {
  std::uint32_t source_id = 0;
  std::uint64_t seq = 0;
  Step step = 0;
  double time_s = 0.0;
  std::string component;
  std::string kind;
  std::int32_t severity = 0;
  std::string detail;  // JSON object
};

struct TargetState {
  std::uint32_t target_id = 0;
  Step step = 0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};

struct TopicCount {
  std::string topic;
  std::uint64_t written = 0;
  std::uint64_t received = 0;
  std::uint64_t dropped = 0;
};

struct PublisherReport {
  std::string process;
  std::uint32_t pid = 0;
  std::vector<TopicCount> counts;
};

inline const char* to_string(Mode m) {
  switch (m) {
    case Mode::Starting: return "starting";
    case Mode::Individual: return "individual";
    case Mode::Cooperative: return "cooperative";
    case Mode::GradientFree: return "gradient_free";
    case Mode::Tracking: return "tracking";
    case Mode::LevelSurface: return "level_surface";
    case Mode::Stopped: return "stopped";
    case Mode::Requesting: return "requesting";
  }
  return "unknown";
}

inline const char* to_string(GroupMsgKind k) {
  switch (k) {
    case GroupMsgKind::Request: return "request";
    case GroupMsgKind::Accept: return "accept";
    case GroupMsgKind::Refuse: return "refuse";
    case GroupMsgKind::Commit: return "commit";
    case GroupMsgKind::Abort: return "abort";
    case GroupMsgKind::Leave: return "leave";
    case GroupMsgKind::Heartbeat: return "heartbeat";
    case GroupMsgKind::Dissolve: return "dissolve";
    case GroupMsgKind::Merge: return "merge";
  }
  return "unknown";
}

}  // namespace swarm::msg
