// The scenario's `strategy` section, one parser per type (docs/SCENARIOS.md), and the checks of a
// strategy against the agents. Private to swarm_scenario.
#include <iterator>
#include <string>

#include "sections.hpp"

namespace swarm::scenario::detail {
namespace {

// One parser per strategy type; a new type adds a row to kStrategies and a member to StrategySpec.
void parse_gradient(const MapReader& m, StrategySpec& s) {
  m.allow({"type", "step", "perturbation"});
  s.gradient.step = m.number("step", s.gradient.step, Range::Positive);
  s.gradient.perturbation = m.number("perturbation", s.gradient.perturbation, Range::NonNegative);
}

void parse_switching_keys(const MapReader& m, StrategySpec& s, bool individual_phase) {
  std::vector<std::string> keys = {
      "type", "step", "perturbation", "mu",     "r_c",       "snr_memory",     "switch_back", "filter", "gamma", "Q",
      "W",    "V",    "P0",           "radius", "coop_step", "formation_gain", "nmin"};
  if (individual_phase)
    for (const char* k : {"memory", "rho", "epsilon", "z_min", "simplified", "request_delay", "groups"})
      keys.emplace_back(k);
  m.allow(keys);
  s.gradient.step = m.number("step", s.gradient.step, Range::Positive);
  s.gradient.perturbation = m.number("perturbation", s.gradient.perturbation, Range::NonNegative);
  SwitchingParams& w = s.switching;
  if (individual_phase) {
    w.memory = static_cast<int>(m.unsigned_integer("memory", w.memory, 1, kMaxWindowSteps));
    w.rho = m.number("rho", w.rho, Range::NonNegative);
    w.epsilon = m.number("epsilon", w.epsilon, Range::NonNegative);
    w.z_min = m.number("z_min", w.z_min);
    w.simplified = m.boolean("simplified", !(m.has("rho") || m.has("epsilon")));
    if (w.simplified && (w.rho > 0 || w.epsilon > 0))
      m.fail_at("simplified", "the simplified condition (Sec. 6.3.1) is rho = epsilon = 0");
    w.request_delay = static_cast<int>(m.unsigned_integer("request_delay", 0, 0, kMaxWindowSteps));
    w.groups = m.choice("groups", Groups::many, "group policy");
  }
  w.switch_back = m.boolean("switch_back", individual_phase);
  w.mu = m.number("mu", w.mu, Range::Positive);
  if (w.mu <= 1.0) m.fail_at("mu", "must be > 1 (Alg. 6.2.1)");
  w.r_c = static_cast<int>(m.unsigned_integer("r_c", m.has("memory") ? w.memory : w.r_c, 0, kMaxWindowSteps));
  w.snr_memory =
      static_cast<int>(m.unsigned_integer("snr_memory", m.has("memory") ? w.memory : w.snr_memory, 0, kMaxWindowSteps));
  w.filter = m.choice("filter", w.filter, "cooperative filter");
  w.gamma = m.number("gamma", w.gamma, Range::Positive);
  w.q = m.number("Q", w.q, Range::Positive);
  w.w = m.number("W", w.w, Range::Positive);
  w.v = m.number("V", w.v, Range::NonNegative);
  w.p0 = m.number("P0", w.p0, Range::Positive);
  w.radius = m.number("radius", w.radius, Range::Positive);
  w.step = m.number("coop_step", s.gradient.step, Range::Positive);
  w.formation_gain = m.number("formation_gain", w.formation_gain, Range::Positive);
  if (w.formation_gain > 1.0) m.fail_at("formation_gain", "must be in (0, 1]");
  if (m.has("nmin")) {
    const MapReader n = m.map("nmin");
    n.allow({"variant", "p", "epsilon", "m", "estimator", "delta_z"});
    w.nmin.variant = n.choice("variant", w.nmin.variant, "N_min variant");
    w.nmin.p = n.number("p", w.nmin.p, Range::Probability);
    if (w.nmin.p <= 0.0 || w.nmin.p >= 1.0) n.fail_at("p", "must be in (0, 1)");
    w.nmin.epsilon = n.number("epsilon", w.nmin.epsilon, Range::NonNegative);
    w.nmin.m = n.number("m", w.nmin.m, Range::Positive);
    w.nmin.estimator = n.choice("estimator", w.nmin.estimator, "noise estimator");
    w.nmin.delta_z = n.choice("delta_z", w.nmin.delta_z, "estimate of |z(r_k+1) - z(r_k)|");
  }
}

void parse_switching(const MapReader& m, StrategySpec& s) { parse_switching_keys(m, s, true); }
void parse_cooperative(const MapReader& m, StrategySpec& s) { parse_switching_keys(m, s, false); }

void parse_fish(const MapReader& m, StrategySpec& s) {
  std::vector<std::string> keys = {"type", "k", "C", "kp", "spacing", "y_offset", "max_speed"};
  if (s.type == StrategyType::fish_two) {
    keys.emplace_back("epsilon1");
    keys.emplace_back("epsilon_back");
  }
  if (s.type == StrategyType::fish_rigid) keys.emplace_back("kd");
  m.allow(keys);
  FishSpec& f = s.fish;
  if (s.type == StrategyType::fish_rigid) f.c = 0.0;  // eq. (85): C replaced by the perpendicular feedback
  f.k = m.number("k", f.k, Range::Positive);
  f.c = m.number("C", f.c);
  f.kp = m.number("kp", f.kp, Range::Positive);
  f.kd = m.number("kd", f.kd, Range::NonNegative);
  f.spacing = m.number("spacing", f.spacing, Range::Positive);
  f.epsilon1 = m.number("epsilon1", f.epsilon1, Range::NonNegative);
  f.epsilon_back = m.number("epsilon_back", f.epsilon_back, Range::NonNegative);
  if (m.has("epsilon_back") && f.epsilon_back < f.epsilon1) m.fail_at("epsilon_back", "must be >= epsilon1");
  f.y_offset = m.number("y_offset", f.y_offset);
  f.max_speed = m.number("max_speed", f.max_speed, Range::NonNegative);
}

void parse_track_bearing(const MapReader& m, StrategySpec& s) {
  m.allow({"type", "target", "targets", "sigma_w", "sigma_v", "group_size", "merge", "memory", "K1", "K2", "as_printed",
           "speed", "cost_weight", "P0_position", "P0_velocity"});
  TrackSpec& t = s.track;
  const auto target_of = [](const MapReader& g) {
    g.allow({"position", "velocity", "turn_rate"});
    TargetSpec ts;
    ts.position = g.point("position", ts.position, 2);
    ts.velocity = g.point("velocity", ts.velocity, 2);
    ts.turn_rate = g.number("turn_rate", ts.turn_rate);
    return ts;
  };
  if (m.has("target") && m.has("targets"))
    m.fail_at("targets", "give either target (one) or targets (a list), not both");
  if (m.has("target")) t.targets = {target_of(m.map("target"))};
  if (m.has("targets")) {
    const auto items = m.sequence("targets");
    if (items.empty() || items.size() > 16)
      m.fail_at("targets", "a list of 1 to 16 targets, each {position, velocity, turn_rate}");
    t.targets.clear();
    for (std::size_t i = 0; i < items.size(); ++i)
      t.targets.push_back(
          target_of(MapReader(items[i], m.key_path("targets") + "[" + std::to_string(i) + "]", m.file(), m.errors())));
  }
  t.sigma_w = m.number("sigma_w", t.sigma_w, Range::Positive);
  t.sigma_v = m.number("sigma_v", t.sigma_v, Range::NonNegative);
  t.group_size = static_cast<int>(m.unsigned_integer("group_size", static_cast<std::uint64_t>(t.group_size), 2,
                                                     static_cast<std::uint64_t>(kMaxAgents)));
  t.merge = m.boolean("merge", t.merge);
  t.memory = static_cast<int>(m.unsigned_integer("memory", static_cast<std::uint64_t>(t.memory), 1, kMaxWindowSteps));
  t.k1 = m.number("K1", t.k1);
  t.k2 = m.number("K2", t.k2, Range::Positive);
  t.as_printed = m.boolean("as_printed", t.as_printed);
  t.speed = m.number("speed", t.speed, Range::NonNegative);
  t.cost_weight = m.number("cost_weight", t.cost_weight, Range::Positive);
  t.p0_position = m.number("P0_position", t.p0_position, Range::Positive);
  t.p0_velocity = m.number("P0_velocity", t.p0_velocity, Range::Positive);
}

void parse_surface_curve(const MapReader& m, StrategySpec& s) {
  m.allow({"type", "level", "speed", "mu", "level_gain", "side", "normal_offset", "orientation_deg", "smoothing", "V",
           "W", "P0", "symmetric", "start_direction_deg"});
  SurfaceCurveSpec& c = s.surface;
  c.level = m.number("level", c.level);
  c.speed = m.number("speed", c.speed, Range::Positive);
  c.mu = m.number("mu", c.mu, Range::Positive);
  c.level_gain = m.number("level_gain", c.level_gain, Range::Positive);
  c.side = m.number("side", c.side, Range::Positive);
  c.normal_offset = m.number("normal_offset", c.normal_offset, Range::Positive);
  c.orientation =
      m.number("orientation_deg", c.orientation * 180.0 / 3.14159265358979323846) * 3.14159265358979323846 / 180.0;
  c.smoothing = m.number("smoothing", c.smoothing, Range::Probability);
  if (c.smoothing <= 0.0) m.fail_at("smoothing", "must be in (0, 1]");
  c.q = m.number("V", c.q, Range::NonNegative);
  c.w = m.number("W", c.w, Range::NonNegative);
  c.p0 = m.number("P0", c.p0, Range::Positive);
  c.symmetric = m.boolean("symmetric", c.symmetric);
  c.start_direction_deg = m.number("start_direction_deg", c.start_direction_deg);
}

struct StrategyParser {
  StrategyType type;
  void (*parse)(const MapReader&, StrategySpec&);
};
constexpr StrategyParser kStrategies[] = {
    {StrategyType::gradient, parse_gradient},           {StrategyType::switching, parse_switching},
    {StrategyType::cooperative, parse_cooperative},     {StrategyType::fish_two, parse_fish},
    {StrategyType::fish_nonrigid, parse_fish},          {StrategyType::fish_rigid, parse_fish},
    {StrategyType::track_bearing, parse_track_bearing}, {StrategyType::surface_curve, parse_surface_curve},
};
static_assert(std::size(kStrategies) == std::size(kStrategyTypeNames), "a parser for every strategy type");

}  // namespace

StrategySpec parse_strategy(const MapReader& m) {
  StrategySpec s;
  s.type = m.choice("type", s.type, "strategy type");
  for (const auto& p : kStrategies)
    if (s.type == p.type) p.parse(m, s);
  return s;
}

void check_strategy(const MapReader& st, const StrategySpec& s, const AgentsSpec& agents, int dims) {
  using T = StrategyType;
  const T t = s.type;
  const std::string count = std::to_string(agents.count);
  if (t == T::fish_two && agents.count != 2)
    st.fail_at("type", "fish_two needs exactly 2 agents (agents.count is " + count + ")");
  if ((t == T::fish_nonrigid || t == T::fish_rigid) && agents.count < 2)
    st.fail_at("type", std::string(to_string(t)) + " needs at least 2 agents");
  if (t == T::cooperative && agents.count < 3)
    st.fail_at("type", "a cooperative 2D group needs at least 3 agents ([z, grad z] observable)");
  if (t == T::track_bearing) {
    const int g = s.track.group_size;
    if (agents.count < 2 || agents.count % g != 0)
      st.fail_at("group_size",
                 "agents.count (" + count + ") must be a positive multiple of group_size (" + std::to_string(g) + ")");
    const int groups = agents.count / g, targets = static_cast<int>(s.track.targets.size());
    if (groups < targets)
      st.fail_at("targets", std::to_string(targets) + " targets for " + std::to_string(groups) +
                                " groups: every target needs a group (group g tracks target g mod " +
                                std::to_string(targets) + ")");
    if (s.track.merge && groups <= targets)
      st.fail_at("merge", "merging needs two groups on one target (" + std::to_string(groups) + " groups for " +
                              std::to_string(targets) + (targets == 1 ? " target)" : " targets)"));
  }
  if (t == T::surface_curve) {
    if (dims != 3) st.fail_at("type", "surface_curve needs a 3D field (cylinder3d or ellipsoid3d)");
    if (agents.count < 6)
      st.fail_at(
          "type",
          "surface_curve needs N >= 6 agents (Prop. 7.2.4: N - 3 >= 3 in-plane agents); agents.count is " + count);
    if (agents.count == 7 && s.surface.symmetric)
      st.fail_at("type",
                 "7 agents in the symmetric Fig. 38 layout violate condition (138) (Prop. 7.2.4); "
                 "use 6 or >= 8, or symmetric: false");
  }
}

}  // namespace swarm::scenario::detail
