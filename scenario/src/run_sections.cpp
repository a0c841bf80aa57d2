// The scenario's `agents`, `clock`, `stop` and `observers` sections (docs/SCENARIOS.md). Private
// to swarm_scenario.
#include <algorithm>

#include "sections.hpp"

namespace swarm::scenario::detail {

std::string packed_agents_limit(int per_process) {
  const std::string k = std::to_string(per_process);
  if (max_run_agents(per_process) == kMaxPackedAgents)
    return "at most " + std::to_string(kMaxPackedAgents) + " agents in pack mode (agents.per_process " + k + ")";
  return "at most " + std::to_string(max_run_agents(per_process)) + " agents with agents.per_process " + k + " (" +
         std::to_string(kMaxAgents) + " processes of " + k + " agents: a DDS domain holds " +
         std::to_string(kMaxParticipantsPerDomain) + " participants)";
}

AgentsSpec parse_agents(const MapReader& m, int dims) {
  m.allow({"count", "positions", "region", "max_step", "motion", "max_turn_rate", "external", "per_process"});
  AgentsSpec a;
  a.per_process = static_cast<int>(m.unsigned_integer("per_process", 1, 1, kMaxAgentsPerProcess));
  // The domain holds processes: with one agent each, kMaxAgents agents; packed, more.
  const auto too_many = [&](std::uint64_t c) { return c > static_cast<std::uint64_t>(max_run_agents(a.per_process)); };
  const std::string packed_limit = packed_agents_limit(a.per_process);
  if (m.has("positions") && m.has("region")) m.fail_at("region", "give either positions or region, not both");
  if (!m.has("positions") && !m.has("region"))
    m.fail_here("needs the agents' starts: positions: [[x, y], ...] or region: {min: [...], max: [...]}");
  if (m.has("positions")) {
    const auto items = m.sequence("positions");
    if (items.empty()) m.fail_at("positions", "needs at least one position");
    if (a.per_process > 1 && too_many(items.size()))
      m.fail_at("positions", packed_limit + ", got " + std::to_string(items.size()) + " positions");
    if (a.per_process == 1 && items.size() > static_cast<std::size_t>(kMaxAgents))
      m.fail_at("positions", "at most " + std::to_string(kMaxAgents) + " agents (" +
                                 std::to_string(kMaxParticipantsPerDomain) + " DDS participants per domain), got " +
                                 std::to_string(items.size()) + " positions");
    for (std::size_t i = 0; i < items.size(); ++i)
      a.positions.push_back(
          MapReader::to_point(items[i], m.key_path("positions") + "[" + std::to_string(i) + "]", m.file(), dims));
    a.count = static_cast<int>(a.positions.size());
  } else {
    const MapReader r = m.map("region");
    r.allow({"min", "max"});
    a.region_min = r.required_point("min", dims);
    a.region_max = r.required_point("max", dims);
    for (int k = 0; k < dims; ++k)
      if (a.region_min[k] > a.region_max[k])
        r.fail_at("max", "region max must be >= min in every coordinate (coordinate " + std::to_string(k) + ")");
  }
  if (m.has("count")) {
    const std::uint64_t c = m.unsigned_integer("count", 3, 1);
    if (a.per_process > 1 && too_many(c)) m.fail_at("count", packed_limit + ", got " + std::to_string(c));
    if (a.per_process == 1 && c > static_cast<std::uint64_t>(kMaxAgents))
      m.fail_at("count", "at most " + std::to_string(kMaxAgents) + " agents (a DDS domain holds " +
                             std::to_string(kMaxParticipantsPerDomain) + " participants, " +
                             std::to_string(kProcessesBesideAgents) +
                             " of them the field service, the recorder and the launcher), got " + std::to_string(c));
    if (!a.positions.empty() && c > a.positions.size())
      m.fail_at("count",
                "count " + std::to_string(c) + " but only " + std::to_string(a.positions.size()) + " positions given");
    a.count = static_cast<int>(c);
  }
  a.max_step = m.number("max_step", a.max_step, Range::Positive);
  a.motion = m.choice("motion", a.motion, "motion model");
  if (m.has("max_turn_rate") && a.motion != Motion::unicycle)
    m.fail_at("max_turn_rate", "applies to motion: unicycle only");
  a.max_turn_rate = m.number("max_turn_rate", a.max_turn_rate, Range::NonNegative);
  if (m.has("external")) {
    const auto items = m.sequence("external");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string at = m.key_path("external") + "[" + std::to_string(i) + "]";
      const double v = MapReader::to_number(items[i], at, m.file(), Range::NonNegative);
      if (v != static_cast<double>(static_cast<int>(v)) || v >= a.count)
        detail::fail(m.file(), items[i], at,
                     "an agent id in 0.." + std::to_string(a.count - 1) + " (agents.count is " +
                         std::to_string(a.count) + "), got " + items[i].Scalar());
      const int id = static_cast<int>(v);
      if (std::find(a.external.begin(), a.external.end(), id) != a.external.end())
        detail::fail(m.file(), items[i], at, "agent " + std::to_string(id) + " is listed twice");
      a.external.push_back(id);
    }
    std::sort(a.external.begin(), a.external.end());
  }
  return a;
}

ObserversSpec parse_observers(const MapReader& m) {
  m.allow({"count", "timeout_s"});
  ObserversSpec o;
  o.count = static_cast<int>(m.unsigned_integer("count", 0, 0, kMaxObservers));
  o.timeout_s = m.number_in("timeout_s", o.timeout_s, 0.0, kMaxObserverTimeoutS, true);
  return o;
}
ClockSpec parse_clock(const MapReader& m) {
  m.allow({"mode", "start", "dt", "rate_hz", "step_timeout_s"});
  ClockSpec c;
  c.lockstep = m.choice("mode", "lockstep", {"lockstep", "wallclock"}, "clock mode") == "lockstep";
  c.start = m.choice("start", c.start, "clock start");
  c.dt = m.number_in("dt", c.dt, 0.0, kMaxDt, true);
  c.rate_hz = m.number_in("rate_hz", c.rate_hz, kMinRateHz, kMaxRateHz);
  c.step_timeout_s = m.number_in("step_timeout_s", c.step_timeout_s, kMinStepTimeoutS, kMaxStepTimeoutS);
  return c;
}

StopSpec parse_stop(const MapReader& m) {
  m.allow({"max_steps", "value_tolerance", "distance_tolerance", "require"});
  StopSpec s;
  s.max_steps = m.unsigned_integer("max_steps", s.max_steps, 1, kMaxSteps);
  s.value_tolerance = m.optional_number("value_tolerance", Range::Positive);
  s.distance_tolerance = m.optional_number("distance_tolerance", Range::Positive);
  s.require_all = m.choice("require", "any", {"any", "all"}, "stop requirement") == "all";
  return s;
}
}  // namespace swarm::scenario::detail
