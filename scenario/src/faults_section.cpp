#include "faults_section.hpp"

#include <cmath>

namespace swarm::scenario::detail {
namespace {

faults::Fault parse_fault(const MapReader& m, int agents) {
  faults::Fault f;
  const std::string kind = m.choice("kind", "", faults::kind_names(), "fault kind");
  f.kind = *faults::kind_from_string(kind);
  std::vector<std::string> allowed = faults::keys_of(f.kind);
  allowed.insert(allowed.end(), {"kind", "step", "time_s"});
  m.allow(allowed);
  if (m.has("step")) f.at_step = m.unsigned_integer("step", 0);
  if (m.has("time_s")) f.at_time_s = m.number("time_s", 0.0, Range::NonNegative);
  f.target = m.string("target", "");
  f.duration_s = m.number("duration_s", f.duration_s, Range::NonNegative);
  if (m.has("steps")) f.steps = m.unsigned_integer("steps", 0, 1);
  f.after_s = m.number("after_s", f.after_s, Range::NonNegative);
  if (m.has("topic")) {
    f.topic = m.string("topic", "");
    const std::string full = faults::normalize_topic(f.topic);
    if (!full.empty()) f.topic = full;
  }
  f.fraction = m.number("fraction", f.fraction);
  f.delay_ms = m.number("delay_ms", f.delay_ms);
  f.offset_s = m.number("offset_s", f.offset_s);
  f.layer = m.string("layer", f.layer);
  if (m.has("agents")) {
    const auto items = m.sequence("agents");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const double a = MapReader::to_number(items[i], m.key_path("agents") + "[" + std::to_string(i) + "]", m.file(),
                                            Range::NonNegative);
      if (a != std::floor(a)) m.fail_at("agents", "agent ids are whole numbers");
      f.agents.push_back(static_cast<msg::AgentId>(a));
    }
  }
  if (const auto e = faults::validate(f, agents)) {
    if (e->key.empty() || !m.has(e->key)) m.fail_here(e->message);
    m.fail_at(e->key, e->message);
  }
  return f;
}

}  // namespace

void parse_faults_section(const MapReader& top, Scenario& s) {
  if (top.has("faults")) {
    const auto items = top.sequence("faults");
    for (std::size_t i = 0; i < items.size(); ++i)
      s.faults.push_back(parse_fault(MapReader(items[i], "faults[" + std::to_string(i) + "]", top.file(), top.errors()),
                                     s.agents.count));
  }
  if (top.has("script")) {
    const auto items = top.sequence("script");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const MapReader m(items[i], "script[" + std::to_string(i) + "]", top.file(), top.errors());
      m.allow({"step", "agent", "request_help"});
      faults::ScriptedHelp h;
      h.step = m.unsigned_integer("step", 0);
      if (!m.has("agent")) m.fail_here("needs `agent` (the agent that asks for help)");
      h.agent = static_cast<msg::AgentId>(m.unsigned_integer("agent", 0));
      if (static_cast<int>(h.agent) >= s.agents.count)
        m.fail_at("agent", "the run has agents 0.." + std::to_string(s.agents.count - 1));
      if (!m.has("request_help")) m.fail_here("needs `request_help: NMIN` (the group size asked for)");
      h.n_min = static_cast<std::uint32_t>(m.unsigned_integer("request_help", 3, 2));
      for (const auto& other : s.script)
        if (other.agent == h.agent) m.fail_at("agent", "agent " + std::to_string(h.agent) + " already has a request");
      s.script.push_back(h);
    }
  }
}

}  // namespace swarm::scenario::detail
