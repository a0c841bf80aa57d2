#pragma once
// Faults inside the transport: what one process does to its own DDS samples. The launcher
// writes a ProcessFaults per process (RUN_DIR/faults/<process>.json, passed with --faults); the
// process's swarm_dds consults it on every write (drop, delay) and every take (a partition's
// "ignore what these agents send"), and its runtime clock adds clock_offset_s (skew).
// Decisions are pure and deterministic: whether a sample is dropped depends only on
// (seed, rule, topic, sender, step, seq), never on arrival order.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/faults/fault.hpp"

namespace swarm::faults {

enum class Action { Drop, Delay, Ignore };
const char* to_string(Action a);

struct Rule {
  std::uint64_t id = 0;  // the fault it comes from (part of the drop decision's seed)
  Action action = Action::Drop;
  std::vector<std::string> topics;               // full topic names
  double fraction = 1.0;                         // Drop
  double delay_ms = 0.0;                         // Delay
  std::vector<msg::AgentId> senders;             // Ignore: samples these agents sent; Drop/Delay: empty = all
  std::optional<msg::Step> from_step, to_step;   // active for sample steps in [from, to)
  std::optional<double> from_time_s, to_time_s;  // and/or wall times in [from, to) (absolute, s)
};

struct ProcessFaults {
  std::uint64_t seed = 0;
  double clock_offset_s = 0.0;  // added to runtime::wall_seconds()
  std::vector<Rule> rules;
  bool empty() const { return rules.empty() && clock_offset_s == 0.0; }
};

// What the transport knows about one sample.
struct SampleInfo {
  std::string_view topic;
  std::optional<msg::AgentId> sender;  // the agent the sample is from (or for, for readings)
  std::optional<msg::Step> step;
  std::uint64_t seq = 0;  // distinguishes samples of one sender and step
  double now_s = 0.0;     // wall clock
};

struct Decision {
  bool drop = false;
  double delay_ms = 0.0;
  std::optional<std::uint64_t> rule;  // the rule that decided
};

// Whether `r` is active for this sample (topic, sender filter, step and time windows).
bool applies(const Rule& r, const SampleInfo& s);
// On write: the first active Drop rule that draws this sample drops it; otherwise the largest
// active Delay.
Decision on_write(const ProcessFaults& pf, const SampleInfo& s);
// On take: an active Ignore rule for the sample's sender hides it (a partition).
bool ignore_on_read(const ProcessFaults& pf, const SampleInfo& s);

// The rules a fault puts into a process's file. `process` is "agent-N", "field_service" or
// "recorder"; `agents` the run's size. The window starts at `from_step` (step windows) or at
// wall time `from_wall_s` (duration windows). Drop and delay go to every process but the
// recorder (each writes only its own topics); a partition only to agents.
std::vector<Rule> rules_for(const Fault& f, std::uint64_t id, const std::string& process, int agents,
                            msg::Step from_step, double from_wall_s);

nlohmann::json to_json(const ProcessFaults& pf);
// Throws std::invalid_argument on a malformed file.
ProcessFaults process_faults_from_json(const nlohmann::json& j);

}  // namespace swarm::faults
