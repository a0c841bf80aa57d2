#pragma once
// One fault to inject into a run: what (kind), when (a world step or seconds since the run
// started), on whom (a process, a group role, a topic, a set of agents) and for how long.
// Written in a scenario's `faults:` list or sent to a live run by `swarm fault`; docs/FAULTS.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/messages.hpp"

namespace swarm::faults {

enum class Kind {
  Kill,       // SIGKILL a process
  Pause,      // SIGSTOP a process, SIGCONT after duration_s (0: until a resume)
  Resume,     // SIGCONT a paused process
  Restart,    // SIGKILL an agent, start a new incarnation after after_s
  Drop,       // drop `fraction` of one topic's samples for a window
  Delay,      // hold one topic's samples delay_ms for a window
  Partition,  // `agents` hear nobody else and nobody else hears them, for a window
  Skew,       // shift an agent's clock (runtime::wall_seconds) by offset_s
  // SIGKILL the process that runs `target` (agent-N): in pack mode (swarm run
  // --agents-per-process K) the whole pack, every agent in it; otherwise the same as Kill.
  KillProcess,
};
const char* to_string(Kind k);
std::optional<Kind> kind_from_string(const std::string& s);
std::vector<std::string> kind_names();  // in the order of the docs

// Targets that name a role rather than a process; resolved when the fault fires, from the
// groups the run has announced (swarm/group/state): the estimator (lowest id, Alg. 6.3.1) of the
// first live group, or its highest-id member that is not the estimator.
inline constexpr const char* kGroupEstimator = "group_estimator";
inline constexpr const char* kGroupMember = "group_member";
inline constexpr const char* kFieldService = "field_service";
inline constexpr const char* kRecorder = "recorder";

struct Fault {
  Kind kind = Kind::Kill;
  std::optional<msg::Step> at_step;  // fires once the world's clock reaches this step, or
  std::optional<double> at_time_s;   // this many seconds after the run started (exactly one)
  std::string target;  // kill/kill-process/pause/resume/restart/skew: agent-N | field_service | recorder | group_member
                       // | group_estimator
  double duration_s = 0.0;           // pause: how long; drop/delay/partition: window in seconds (or `steps`)
  std::optional<msg::Step> steps;    // drop/delay/partition: window in world steps
  double after_s = 0.5;              // restart: time between the kill and the new incarnation
  std::string topic;                 // drop/delay: full topic name (swarm/reading, ...)
  double fraction = 1.0;             // drop: share of samples dropped, (0, 1]
  double delay_ms = 0.0;             // delay
  std::vector<msg::AgentId> agents;  // partition: one side (the rest is the other)
  // partition: "transport" (default: swarm's readers ignore the other side's cooperation topics,
  // docs/FAULTS.md) or "network" (every packet between the sides' namespaces is dropped by nft;
  // needs `swarm run --isolation netns`). drop: "transport" (a share of one topic's samples) or
  // "network" (a share of every packet `target` sends, by nft in its namespace).
  std::string layer = "transport";
  double offset_s = 0.0;   // skew
  bool follow_up = false;  // internal: the end of a pause/restart/window (Schedule)
};

// The keys a scenario item of this kind may have (besides `kind`, `step`, `time_s`).
std::vector<std::string> keys_of(Kind k);

// Topics a drop or delay may name (full names); short forms ("reading", "group/msg") are accepted
// by normalize_topic. swarm/event, swarm/clock, swarm/report and swarm/group/state are not:
// the run's record and the lock-step barrier must not be faulted from inside.
const std::vector<std::string>& faultable_topics();
// Topics a partition cuts between agents: the cooperation traffic (group protocol, measurements,
// estimates, switches); poses stay visible (the lock-step barrier waits for them).
const std::vector<std::string>& partition_topics();
// "reading" -> "swarm/reading"; "" when it is not a faultable topic.
std::string normalize_topic(const std::string& name);

// "agent-7" -> 7.
std::optional<msg::AgentId> agent_of(const std::string& target);

struct FaultError {
  std::string key;  // the offending key ("" for the item as a whole)
  std::string message;
};
// Checks a fault against a run of `agents` agents. nullopt when it is valid.
std::optional<FaultError> validate(const Fault& f, int agents);

// The JSON form (control messages of `swarm fault`, the run's events): the scenario keys.
nlohmann::json to_json(const Fault& f);
// Throws std::invalid_argument naming the key on a malformed object (not validate()'s checks).
Fault fault_from_json(const nlohmann::json& j);

// One line for logs and the CLI: "kill agent-3 at step 40", "drop 20% of swarm/reading for 100 steps at step 50".
std::string describe(const Fault& f);

// A scripted request for help (scenario `script:`; the same as swarm-agent --request-help STEP:NMIN).
struct ScriptedHelp {
  msg::AgentId agent = 0;
  msg::Step step = 0;
  std::uint32_t n_min = 3;
};

}  // namespace swarm::faults
