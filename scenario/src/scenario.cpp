// A scenario file's sections put together (sections.hpp), each checked on its own so that one
// `swarm validate` names every error of a file.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "faults_section.hpp"
#include "sections.hpp"

namespace swarm::scenario {

using namespace detail;

namespace {
std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }
}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    // A second document (after `---`) would be ignored: refuse it rather than run half a file.
    const std::vector<DocumentMarks> docs = read_documents(yaml_text, 2);
    if (docs.size() > 1 && docs[1].start.pos == docs[0].start.pos) {  // the parser is stuck
      const YAML::Mark& at = docs[1].start;
      throw ScenarioError(source_name, at.line >= 0 ? at.line + 1 : 0, "(yaml)",
                          "malformed YAML: the parser cannot read past column " + std::to_string(at.column + 1));
    }
    if (docs.size() > 1) {
      const int line = docs[1].root.line >= 0 ? docs[1].root.line + 1 : 0;
      throw ScenarioError(source_name, line, "(yaml)",
                          "a scenario is one YAML document; a second one (after ---) starts here");
    }
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "(yaml)", e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw ScenarioError(source_name, 0, "", "empty scenario");
  for (const Override& o : overrides) apply_override(root, o);
  // Each part below is checked on its own, so that one run of `swarm validate` names every error
  // (detail::Errors); a check that depends on another part runs only when that part is good.
  Errors errors;
  const MapReader top(root, "", source_name, &errors);
  top.allow({"name", "description", "seed", "field", "noise", "latency", "agents", "strategy", "clock", "stop",
             "on_agent_exit", "security", "observers", "dds", "faults", "script"});

  Scenario s;
  s.source_path = source_name;
  if (overrides.empty()) {
    s.text = yaml_text;
  } else {
    YAML::Emitter out;
    out << root;
    s.text = "# " + source_name + " with --set";
    for (const Override& o : overrides) s.text += " " + o.path + "=" + o.value;
    s.text += "\n" + std::string(out.c_str()) + "\n";
  }
  errors.collect([&] {
    s.name = top.string("name", stem(source_name));
    if (s.name.empty()) top.fail_at("name", "must not be empty");
  });
  s.description = top.string("description", "");
  s.seed = top.unsigned_integer("seed", s.seed);

  const bool field_ok = errors.collect([&] { s.world.field = parse_field(top.map("field")); });
  // The agents' points have the field's dimension: they are checked when its kind is known.
  std::optional<field::FieldKind> kind;
  if (const YAML::Node f = top.node("field"); f.IsMap())
    for (const auto& kv : f)
      if (kv.first.Scalar() == "kind" && kv.second.IsScalar()) kind = field::parse_field_kind(kv.second.Scalar());
  const bool kind_known = kind.has_value();
  const int dims = kind ? field::dims_of(*kind) : 2;
  if (top.has("noise")) errors.collect([&] { s.world.noise = parse_noise(top.map("noise"), dims); });
  if (top.has("latency")) errors.collect([&] { s.world.latency = parse_latency(top.map("latency")); });
  const bool agents_ok = kind_known && errors.collect([&] { s.agents = parse_agents(top.map("agents"), dims); });
  if (top.has("strategy"))
    errors.collect([&] {
      const MapReader st = top.map("strategy");
      s.strategy = parse_strategy(st);
      if (agents_ok) check_strategy(st, s.strategy, s.agents, dims);
    });
  if (top.has("clock")) errors.collect([&] { s.clock = parse_clock(top.map("clock")); });
  if (s.strategy.type == StrategyType::track_bearing) {  // the world moves the target and hands out its bearings
    const TrackSpec& t = s.strategy.track;
    for (const TargetSpec& ts : t.targets)
      s.world.targets.push_back(
          field::MovingTarget{ts.position.head<2>(), ts.velocity.head<2>(), ts.turn_rate, t.sigma_w, s.clock.dt});
  }
  if (top.has("stop")) errors.collect([&] { s.stop = parse_stop(top.map("stop")); });
  s.on_agent_exit = top.choice("on_agent_exit", s.on_agent_exit, "on_agent_exit policy");
  s.security = top.choice("security", s.security, "security mode");
  if (top.has("dds"))
    errors.collect([&] {
      const MapReader d = top.map("dds");
      d.allow({"naming"});
      s.dds.naming = d.choice("naming", s.dds.naming, "DDS naming");
    });
  if (agents_ok) errors.collect([&] { parse_faults_section(top, s); });  // agent ids are checked
  if (top.has("observers"))
    errors.collect([&] {
      const MapReader o = top.map("observers");
      s.observers = parse_observers(o);
      const int agent_procs = agent_processes(s.agents.count, s.agents.per_process);
      if (agents_ok && agent_procs + kProcessesBesideAgents + s.observers.count > kMaxParticipantsPerDomain)
        o.fail_at("count", std::to_string(s.observers.count) + " observers beside " + std::to_string(agent_procs) +
                               (s.agents.per_process > 1 ? " agent processes" : " agents") + " and " +
                               std::to_string(kProcessesBesideAgents) + " other processes exceed the " +
                               std::to_string(kMaxParticipantsPerDomain) + " DDS participants of a domain");
    });
  if (agents_ok && s.security == Security::secure && !s.agents.external.empty())
    errors.collect([&] {
      top.map("agents").fail_at("external",
                                "external agents need plain mode (security: plain): a program outside the run has "
                                "no credentials of the run's CA");
    });

  if (field_ok)
    errors.collect([&] {
      try {
        (void)field::make_field(s.world.field);  // the last word on the field's parameters
      } catch (const std::invalid_argument& e) {
        top.fail_at("field", e.what());
      }
    });
  errors.throw_if_any();
  return s;
}

}  // namespace swarm::scenario
