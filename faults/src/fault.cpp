#include "swarm/faults/fault.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace swarm::faults {
namespace {
struct KindName {
  Kind kind;
  const char* name;
};
constexpr KindName kKinds[] = {{Kind::Kill, "kill"},     {Kind::KillProcess, "kill-process"}, {Kind::Pause, "pause"},
                               {Kind::Resume, "resume"}, {Kind::Restart, "restart"},          {Kind::Drop, "drop"},
                               {Kind::Delay, "delay"},   {Kind::Partition, "partition"},      {Kind::Skew, "skew"}};

bool is_process_kind(Kind k) {
  return k == Kind::Kill || k == Kind::KillProcess || k == Kind::Pause || k == Kind::Resume || k == Kind::Restart ||
         k == Kind::Skew;
}
bool is_window_kind(Kind k) { return k == Kind::Drop || k == Kind::Delay || k == Kind::Partition; }

std::string fmt_num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

const char* to_string(Kind k) {
  for (const auto& e : kKinds)
    if (e.kind == k) return e.name;
  return "?";
}

std::optional<Kind> kind_from_string(const std::string& s) {
  for (const auto& e : kKinds)
    if (s == e.name) return e.kind;
  return std::nullopt;
}

std::vector<std::string> kind_names() {
  std::vector<std::string> v;
  for (const auto& e : kKinds) v.emplace_back(e.name);
  return v;
}

std::vector<std::string> keys_of(Kind k) {
  switch (k) {
    case Kind::Kill:
    case Kind::KillProcess:
    case Kind::Resume: return {"target"};
    case Kind::Pause: return {"target", "duration_s"};
    case Kind::Restart: return {"target", "after_s"};
    case Kind::Drop: return {"topic", "fraction", "steps", "duration_s", "layer", "target"};
    case Kind::Delay: return {"topic", "delay_ms", "steps", "duration_s"};
    case Kind::Partition: return {"agents", "steps", "duration_s", "layer"};
    case Kind::Skew: return {"target", "offset_s"};
  }
  return {};
}

const std::vector<std::string>& faultable_topics() {
  static const std::vector<std::string> t = {"swarm/reading",   "swarm/measurement",    "swarm/pose",
                                             "swarm/group/msg", "swarm/group/estimate", "swarm/switch",
                                             "swarm/target"};
  return t;
}

const std::vector<std::string>& partition_topics() {
  // Not swarm/pose: in lock-step every agent waits for the pose of each live peer (the step
  // barrier that keeps runs reproducible, docs/ARCHITECTURE.md), so hiding poses would stall
  // every step for clock.step_timeout_s. A partition cuts what agents cooperate over; the nft
  // partition of --isolation netns cuts every packet (docs/FAULTS.md).
  static const std::vector<std::string> t = {"swarm/measurement", "swarm/group/msg", "swarm/group/estimate",
                                             "swarm/switch"};
  return t;
}

std::string normalize_topic(const std::string& name) {
  const std::string full = name.rfind("swarm/", 0) == 0 ? name : "swarm/" + name;
  const auto& t = faultable_topics();
  return std::find(t.begin(), t.end(), full) != t.end() ? full : std::string();
}

std::optional<msg::AgentId> agent_of(const std::string& target) {
  if (target.rfind("agent-", 0) != 0 || target.size() == 6) return std::nullopt;
  const std::string digits = target.substr(6);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return std::nullopt;
  return static_cast<msg::AgentId>(std::stoul(digits));
}

std::optional<FaultError> validate(const Fault& f, int agents) {
  if (f.at_step.has_value() == f.at_time_s.has_value())
    return FaultError{"", "needs exactly one of `step` (a world step) and `time_s` (seconds after the start)"};
  if (f.at_time_s && !(std::isfinite(*f.at_time_s) && *f.at_time_s >= 0))
    return FaultError{"time_s", "must be a number >= 0"};
  if (is_process_kind(f.kind)) {
    if (f.target.empty())
      return FaultError{"target",
                        "names the process: agent-N, field_service, recorder, group_member or group_estimator"};
    const auto a = agent_of(f.target);
    const bool role = f.target == kGroupEstimator || f.target == kGroupMember;
    const bool infra = f.target == kFieldService || f.target == kRecorder;
    if (!a && !role && !infra)
      return FaultError{
          "target",
          "'" + f.target + "' is not a process: agent-N, field_service, recorder, group_member or group_estimator"};
    if (a && static_cast<int>(*a) >= agents)
      return FaultError{"target", f.target + ": the run has agents 0.." + std::to_string(agents - 1)};
    if (f.kind == Kind::Restart && infra && f.target == kFieldService)
      return FaultError{"target",
                        "the field service holds the world's state and cannot be restarted mid-run; kill or pause it"};
    if (f.kind == Kind::KillProcess && !a && !role)
      return FaultError{"target",
                        "kill-process kills the process of an agent (agent-N, group_member or group_estimator); "
                        "kill the field service or the recorder with kill"};
    if (f.kind == Kind::Skew && infra)
      return FaultError{"target", "only an agent's clock can be skewed (the field service's is the world's time)"};
  }
  if (f.kind == Kind::Pause && !(std::isfinite(f.duration_s) && f.duration_s >= 0))
    return FaultError{"duration_s", "must be >= 0 (0: until a resume)"};
  if (f.kind == Kind::Restart && !(std::isfinite(f.after_s) && f.after_s >= 0 && f.after_s <= 600))
    return FaultError{"after_s", "must be in [0, 600] seconds"};
  if (is_window_kind(f.kind)) {
    const bool by_steps = f.steps.has_value(), by_time = f.duration_s > 0;
    if (by_steps == by_time)
      return FaultError{"steps", "the window needs exactly one of `steps` (world steps) and `duration_s` (seconds)"};
    if (by_steps && *f.steps == 0) return FaultError{"steps", "must be at least 1"};
    if (!std::isfinite(f.duration_s) || f.duration_s < 0) return FaultError{"duration_s", "must be > 0"};
  }
  if (f.kind == Kind::Drop && f.layer == "network") {
    // nft in the target's namespace: a share of every packet it sends, whatever the topic.
    if (!f.topic.empty())
      return FaultError{"topic",
                        "a network-layer drop cuts packets, not one topic's samples: name a target, not a topic"};
    const auto a = agent_of(f.target);
    if (!a && f.target != kFieldService && f.target != kRecorder)
      return FaultError{
          "target",
          "a network-layer drop names the process whose packets are dropped: agent-N, field_service or recorder"};
    if (a && static_cast<int>(*a) >= agents)
      return FaultError{"target", f.target + ": the run has agents 0.." + std::to_string(agents - 1)};
  } else if (f.kind == Kind::Drop && f.layer != "transport") {
    return FaultError{"layer",
                      "'" + f.layer + "' is not a drop layer: transport (default) or network (nft, --isolation netns)"};
  } else if (f.kind == Kind::Drop && !f.target.empty()) {
    return FaultError{"target",
                      "a drop at the transport layer names a topic, not a target (a target is for layer: network)"};
  }
  if ((f.kind == Kind::Drop && f.layer == "transport") || f.kind == Kind::Delay) {
    std::string valid;
    for (const auto& t : faultable_topics()) valid += (valid.empty() ? "" : ", ") + t;
    if (f.topic.empty()) return FaultError{"topic", "names the topic (" + valid + ")"};
    if (normalize_topic(f.topic).empty())
      return FaultError{"topic", "'" + f.topic + "' cannot be faulted; valid: " + valid};
  }
  if (f.kind == Kind::Drop && !(f.fraction > 0.0 && f.fraction <= 1.0))
    return FaultError{"fraction", "must be in (0, 1]"};
  if (f.kind == Kind::Delay && !(f.delay_ms > 0.0 && f.delay_ms <= 60000.0))
    return FaultError{"delay_ms", "must be in (0, 60000]"};
  if (f.kind == Kind::Partition) {
    if (f.agents.empty()) return FaultError{"agents", "names the agents cut off from the rest, e.g. [0, 1]"};
    std::set<msg::AgentId> seen;
    for (auto a : f.agents) {
      if (static_cast<int>(a) >= agents)
        return FaultError{"agents",
                          "agent " + std::to_string(a) + ": the run has agents 0.." + std::to_string(agents - 1)};
      if (!seen.insert(a).second) return FaultError{"agents", "agent " + std::to_string(a) + " is listed twice"};
    }
    if (static_cast<int>(seen.size()) >= agents)
      return FaultError{"agents", "lists every agent: a partition needs someone on the other side"};
    if (f.layer != "transport" && f.layer != "network")
      return FaultError{
          "layer",
          "'" + f.layer + "' is not a partition layer: transport (default) or network (nft, --isolation netns)"};
  }
  if (f.kind != Kind::Partition && f.kind != Kind::Drop && f.layer != "transport")
    return FaultError{"layer", "only a partition or a drop has a layer (transport or network)"};
  if (f.kind == Kind::Skew && !(std::isfinite(f.offset_s) && std::abs(f.offset_s) <= 3600.0))
    return FaultError{"offset_s", "must be a number of seconds in [-3600, 3600]"};
  return std::nullopt;
}

nlohmann::json to_json(const Fault& f) {
  nlohmann::json j = {{"kind", to_string(f.kind)}};
  if (f.at_step) j["step"] = *f.at_step;
  if (f.at_time_s) j["time_s"] = *f.at_time_s;
  if (is_process_kind(f.kind)) j["target"] = f.target;
  switch (f.kind) {
    case Kind::Pause: j["duration_s"] = f.duration_s; break;
    case Kind::Restart: j["after_s"] = f.after_s; break;
    case Kind::Drop:
      j["fraction"] = f.fraction;
      if (f.layer == "network") {
        j["layer"] = f.layer;
        j["target"] = f.target;
      } else {
        j["topic"] = f.topic;
      }
      break;
    case Kind::Delay:
      j["topic"] = f.topic;
      j["delay_ms"] = f.delay_ms;
      break;
    case Kind::Partition:
      j["agents"] = f.agents;
      if (f.layer != "transport") j["layer"] = f.layer;
      break;
    case Kind::Skew: j["offset_s"] = f.offset_s; break;
    default: break;
  }
  if (is_window_kind(f.kind)) {
    if (f.steps)
      j["steps"] = *f.steps;
    else
      j["duration_s"] = f.duration_s;
  }
  return j;
}

Fault fault_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("a fault is a JSON object");
  Fault f;
  const auto num = [&](const char* key) -> double {
    if (!j[key].is_number()) throw std::invalid_argument(std::string(key) + ": must be a number");
    return j[key].get<double>();
  };
  const auto whole = [&](const char* key) -> msg::Step {
    if (!j[key].is_number_unsigned()) throw std::invalid_argument(std::string(key) + ": must be a whole number >= 0");
    return j[key].get<msg::Step>();
  };
  if (!j.contains("kind") || !j["kind"].is_string()) throw std::invalid_argument("kind: missing");
  const auto k = kind_from_string(j["kind"].get<std::string>());
  if (!k) throw std::invalid_argument("kind: '" + j["kind"].get<std::string>() + "' is not a fault kind");
  f.kind = *k;
  std::vector<std::string> allowed = keys_of(f.kind);
  allowed.insert(allowed.end(), {"kind", "step", "time_s"});
  for (const auto& [key, v] : j.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw std::invalid_argument(key + ": not a key of a " + to_string(f.kind) + " fault");
  }
  if (j.contains("step")) f.at_step = whole("step");
  if (j.contains("time_s")) f.at_time_s = num("time_s");
  if (j.contains("target")) {
    if (!j["target"].is_string()) throw std::invalid_argument("target: must be a string");
    f.target = j["target"].get<std::string>();
  }
  if (j.contains("duration_s")) f.duration_s = num("duration_s");
  if (j.contains("steps")) f.steps = whole("steps");
  if (j.contains("after_s")) f.after_s = num("after_s");
  if (j.contains("topic")) {
    if (!j["topic"].is_string()) throw std::invalid_argument("topic: must be a string");
    f.topic = j["topic"].get<std::string>();
    if (const std::string t = normalize_topic(f.topic); !t.empty()) f.topic = t;
  }
  if (j.contains("fraction")) f.fraction = num("fraction");
  if (j.contains("delay_ms")) f.delay_ms = num("delay_ms");
  if (j.contains("offset_s")) f.offset_s = num("offset_s");
  if (j.contains("layer")) {
    if (!j["layer"].is_string()) throw std::invalid_argument("layer: must be a string");
    f.layer = j["layer"].get<std::string>();
  }
  if (j.contains("agents")) {
    if (!j["agents"].is_array()) throw std::invalid_argument("agents: must be a list of agent ids");
    for (const auto& a : j["agents"]) {
      if (!a.is_number_unsigned()) throw std::invalid_argument("agents: must be a list of agent ids");
      f.agents.push_back(a.get<msg::AgentId>());
    }
  }
  return f;
}

std::string describe(const Fault& f) {
  std::ostringstream s;
  s << to_string(f.kind);
  switch (f.kind) {
    case Kind::Drop:
      if (f.layer == "network")
        s << " " << fmt_num(f.fraction * 100) << "% of " << f.target << "'s packets (network: nft)";
      else
        s << " " << fmt_num(f.fraction * 100) << "% of " << f.topic;
      break;
    case Kind::Delay: s << " " << f.topic << " by " << fmt_num(f.delay_ms) << " ms"; break;
    case Kind::Partition: {
      s << " agents {";
      for (std::size_t i = 0; i < f.agents.size(); ++i) s << (i ? "," : "") << f.agents[i];
      s << "} from the rest";
      if (f.layer == "network") s << " (network: nft)";
      break;
    }
    case Kind::Skew: s << " " << f.target << " by " << fmt_num(f.offset_s) << " s"; break;
    default: s << " " << f.target; break;
  }
  if (f.kind == Kind::Pause && f.duration_s > 0) s << " for " << fmt_num(f.duration_s) << " s";
  if (f.kind == Kind::Restart) s << " after " << fmt_num(f.after_s) << " s";
  if (is_window_kind(f.kind)) {
    if (f.steps)
      s << " for " << *f.steps << " steps";
    else
      s << " for " << fmt_num(f.duration_s) << " s";
  }
  if (f.at_step) s << " at step " << *f.at_step;
  if (f.at_time_s) s << " at " << fmt_num(*f.at_time_s) << " s";
  return s.str();
}

}  // namespace swarm::faults
