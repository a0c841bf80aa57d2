#include "swarm/faults/transport.hpp"

#include <algorithm>
#include <stdexcept>

#include "swarm/core/random.hpp"

namespace swarm::faults {
namespace {
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}
bool contains(const std::vector<msg::AgentId>& v, msg::AgentId a) {
  return std::find(v.begin(), v.end(), a) != v.end();
}
}  // namespace

const char* to_string(Action a) {
  switch (a) {
    case Action::Drop: return "drop";
    case Action::Delay: return "delay";
    case Action::Ignore: return "ignore";
  }
  return "?";
}

bool applies(const Rule& r, const SampleInfo& s) {
  if (std::find(r.topics.begin(), r.topics.end(), s.topic) == r.topics.end()) return false;
  if (!r.senders.empty() && (!s.sender || !contains(r.senders, *s.sender))) return false;
  if (r.from_step || r.to_step) {
    if (!s.step) return false;  // a step window cannot judge a sample without a step
    if (r.from_step && *s.step < *r.from_step) return false;
    if (r.to_step && *s.step >= *r.to_step) return false;
  }
  if (r.from_time_s && s.now_s < *r.from_time_s) return false;
  if (r.to_time_s && s.now_s >= *r.to_time_s) return false;
  return true;
}

Decision on_write(const ProcessFaults& pf, const SampleInfo& s) {
  Decision d;
  for (const Rule& r : pf.rules) {
    if (r.action == Action::Ignore || !applies(r, s)) continue;
    if (r.action == Action::Drop) {
      const std::uint64_t k = derive_seed(
          pf.seed,
          {0xfa017ULL, r.id, fnv1a(s.topic), s.sender ? *s.sender + 1ULL : 0ULL, s.step ? *s.step : ~0ULL, s.seq});
      if (Rng(k).uniform() < r.fraction) return {true, 0.0, r.id};
    } else if (r.delay_ms > d.delay_ms) {
      d.delay_ms = r.delay_ms;
      d.rule = r.id;
    }
  }
  return d;
}

bool ignore_on_read(const ProcessFaults& pf, const SampleInfo& s) {
  for (const Rule& r : pf.rules)
    if (r.action == Action::Ignore && applies(r, s)) return true;
  return false;
}

std::vector<Rule> rules_for(const Fault& f, std::uint64_t id, const std::string& process, int agents,
                            msg::Step from_step, double from_wall_s) {
  if (f.follow_up || process == kRecorder) return {};
  Rule r;
  r.id = id;
  if (f.steps) {
    r.from_step = from_step;
    r.to_step = from_step + *f.steps;
  } else {
    r.from_time_s = from_wall_s;
    r.to_time_s = from_wall_s + f.duration_s;
  }
  if (f.kind == Kind::Drop && f.layer == "network") return {};  // nft (the launcher), not here
  if (f.kind == Kind::Drop || f.kind == Kind::Delay) {
    r.action = f.kind == Kind::Drop ? Action::Drop : Action::Delay;
    r.topics = {normalize_topic(f.topic).empty() ? f.topic : normalize_topic(f.topic)};
    r.fraction = f.fraction;
    r.delay_ms = f.delay_ms;
    return {r};
  }
  if (f.kind == Kind::Partition) {
    if (f.layer == "network") return {};  // nft in the namespaces (the launcher), not here
    const auto self = agent_of(process);
    if (!self) return {};
    r.action = Action::Ignore;
    r.topics = partition_topics();
    const bool inside = contains(f.agents, *self);
    for (int a = 0; a < agents; ++a)
      if (contains(f.agents, static_cast<msg::AgentId>(a)) != inside) r.senders.push_back(static_cast<msg::AgentId>(a));
    return {r};
  }
  return {};
}

nlohmann::json to_json(const ProcessFaults& pf) {
  nlohmann::json rules = nlohmann::json::array();
  for (const Rule& r : pf.rules) {
    nlohmann::json j = {{"id", r.id}, {"action", to_string(r.action)}, {"topics", r.topics}};
    if (r.action == Action::Drop) j["fraction"] = r.fraction;
    if (r.action == Action::Delay) j["delay_ms"] = r.delay_ms;
    if (!r.senders.empty()) j["senders"] = r.senders;
    if (r.from_step) j["from_step"] = *r.from_step;
    if (r.to_step) j["to_step"] = *r.to_step;
    if (r.from_time_s) j["from_time_s"] = *r.from_time_s;
    if (r.to_time_s) j["to_time_s"] = *r.to_time_s;
    rules.push_back(j);
  }
  return {{"seed", pf.seed}, {"clock_offset_s", pf.clock_offset_s}, {"rules", rules}};
}

ProcessFaults process_faults_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("a process fault file is a JSON object");
  try {
    ProcessFaults pf;
    pf.seed = j.value("seed", std::uint64_t{0});
    pf.clock_offset_s = j.value("clock_offset_s", 0.0);
    for (const auto& x : j.value("rules", nlohmann::json::array())) {
      Rule r;
      r.id = x.at("id").get<std::uint64_t>();
      const std::string a = x.at("action").get<std::string>();
      if (a == "drop")
        r.action = Action::Drop;
      else if (a == "delay")
        r.action = Action::Delay;
      else if (a == "ignore")
        r.action = Action::Ignore;
      else
        throw std::invalid_argument("rules: unknown action '" + a + "'");
      r.topics = x.at("topics").get<std::vector<std::string>>();
      r.fraction = x.value("fraction", 1.0);
      r.delay_ms = x.value("delay_ms", 0.0);
      if (x.contains("senders")) r.senders = x["senders"].get<std::vector<msg::AgentId>>();
      if (x.contains("from_step")) r.from_step = x["from_step"].get<msg::Step>();
      if (x.contains("to_step")) r.to_step = x["to_step"].get<msg::Step>();
      if (x.contains("from_time_s")) r.from_time_s = x["from_time_s"].get<double>();
      if (x.contains("to_time_s")) r.to_time_s = x["to_time_s"].get<double>();
      pf.rules.push_back(std::move(r));
    }
    return pf;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("malformed process fault file: ") + e.what());
  }
}

}  // namespace swarm::faults
