#include "swarm/scenario/scenario.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "faults_section.hpp"
#include "swarm/core/random.hpp"
#include "yaml_reader.hpp"

namespace swarm::scenario {

namespace fs = std::filesystem;
using detail::MapReader;
using detail::Range;

namespace {

std::string format_error(const std::string& file, int line, const std::string& key, const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!key.empty()) out += key + ": ";
  return out + message;
}

// Where each of the first `max` documents of `text` starts and where its root node is. Not
// YAML::LoadAll: yaml-cpp 0.7 (Debian 12) loops forever in it, allocating a null document per turn,
// on malformed text such as a leading ',' (the parser reports a document without consuming
// anything; fixed upstream in jbeder/yaml-cpp#1319). Throws YAML::ParserException like YAML::Load.
struct DocumentMarks {
  YAML::Mark start, root;
};
class DocumentReader : public YAML::EventHandler {
 public:
  std::vector<DocumentMarks> docs;
  void OnDocumentStart(const YAML::Mark& m) override {
    docs.push_back({m, m});
    at_root_ = true;
  }
  void OnDocumentEnd() override { at_root_ = false; }
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (at_root_) docs.back().root = m;
    at_root_ = false;
  }
  bool at_root_ = false;
};

std::vector<DocumentMarks> read_documents(const std::string& text, int max) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentReader reader;
  for (int i = 0; i < max && parser.HandleNextDocument(reader); ++i) {}
  return reader.docs;
}

int dims_of(const std::string& kind) { return (kind == "cylinder3d" || kind == "ellipsoid3d") ? 3 : 2; }

// ---- field ----------------------------------------------------------------------------------

field::FieldSpec parse_field(const MapReader& m) {
  const std::string kind = m.choice("kind", "", field::field_kinds(), "field kind");
  field::FieldSpec f = field::default_field_spec(kind);
  const int d = dims_of(kind);
  if (kind == "bowl") {
    m.allow({"kind", "center", "weights", "offset"});
    f.center = m.point("center", f.center, d);
    f.weights = m.point("weights", f.weights, d);
    if (f.weights.x() < 0 || f.weights.y() < 0) m.fail_at("weights", "weights must be >= 0");
    f.offset = m.number("offset", f.offset);
  } else if (kind == "light") {
    m.allow({"kind", "source", "scale", "max"});
    f.light_source = m.point("source", f.light_source, d);
    f.scale = m.number("scale", f.scale, Range::Positive);
    f.max_reading = m.number("max", f.max_reading, Range::Positive);
  } else if (kind == "plume") {
    m.allow({"kind", "base", "sources"});
    f.base = m.number("base", f.base);
    if (m.has("sources")) {
      f.sources.clear();
      const auto items = m.sequence("sources");
      if (items.empty()) m.fail_at("sources", "needs at least one source");
      for (std::size_t i = 0; i < items.size(); ++i) {
        const MapReader s(items[i], m.key_path("sources") + "[" + std::to_string(i) + "]", m.file(), m.errors());
        s.allow({"position", "amplitude", "spread"});
        field::PlumeSource p;
        p.position = s.required_point("position", d);
        p.amplitude = s.number("amplitude", p.amplitude, Range::NonNegative);
        p.spread = s.number("spread", p.spread, Range::Positive);
        f.sources.push_back(p);
      }
    }
  } else if (kind == "cylinder3d") {
    m.allow({"kind", "center", "radius", "level"});
    f.center = m.point("center", f.center, d);
    f.radius = m.number("radius", f.radius, Range::Positive);
    f.level = m.number("level", f.level, Range::Positive);
  } else if (kind == "ellipsoid3d") {
    m.allow({"kind", "center", "semi_axes", "level"});
    f.center = m.point("center", f.center, d);
    f.semi_axes = m.point("semi_axes", f.semi_axes, d);
    if ((f.semi_axes.array() <= 0.0).any()) m.fail_at("semi_axes", "semi-axes must be > 0");
    f.level = m.number("level", f.level, Range::Positive);
  }
  return f;
}

// ---- noise ----------------------------------------------------------------------------------

field::NoiseSpec parse_noise(const MapReader& m, int dims) {
  using K = field::NoiseSpec::Kind;
  field::NoiseSpec n;
  const std::string kind = m.choice("kind", "", {"none", "gaussian", "uniform", "relative"}, "noise kind");
  std::string level_key;
  if (kind == "none") {
    m.allow({"kind"});
    n.kind = K::None;
    return n;
  }
  if (kind == "gaussian") {
    m.allow({"kind", "sigma", "schedule", "regions"});
    n.kind = K::Gaussian;
    n.sigma = m.required_number("sigma", Range::NonNegative);
    level_key = "sigma";
  } else if (kind == "uniform") {
    m.allow({"kind", "half_width", "schedule", "regions"});
    n.kind = K::Uniform;
    n.half_width = m.required_number("half_width", Range::NonNegative);
    level_key = "half_width";
  } else {
    m.allow({"kind", "percent", "distribution", "schedule", "regions"});
    n.kind = K::RelativePercent;
    n.percent = m.required_number("percent", Range::NonNegative);
    n.relative =
        m.choice("distribution", "uniform", {"uniform", "gaussian"}, "relative noise distribution") == "gaussian"
            ? field::NoiseSpec::Relative::Gaussian
            : field::NoiseSpec::Relative::Uniform;
    level_key = "percent";
  }
  if (m.has("schedule")) {
    const auto items = m.sequence("schedule");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const MapReader c(items[i], m.key_path("schedule") + "[" + std::to_string(i) + "]", m.file(), m.errors());
      c.allow({"from_step", level_key});
      field::NoiseChange change;
      if (!c.has("from_step")) c.fail_at("from_step", "required whole number missing");
      change.from_step = c.unsigned_integer("from_step", 0);
      change.level = c.required_number(level_key, Range::NonNegative);
      if (!n.schedule.empty() && change.from_step <= n.schedule.back().from_step)
        c.fail_at("from_step", "steps must increase (previous change is at step " +
                                   std::to_string(n.schedule.back().from_step) + ")");
      n.schedule.push_back(change);
    }
  }
  n.dims = dims;
  if (m.has("regions")) {
    const auto items = m.sequence("regions");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const MapReader r(items[i], m.key_path("regions") + "[" + std::to_string(i) + "]", m.file(), m.errors());
      r.allow({"min", "max", level_key});
      field::NoiseRegion region;
      region.min = r.required_point("min", dims);
      region.max = r.required_point("max", dims);
      for (int k = 0; k < dims; ++k)
        if (region.min[k] > region.max[k])
          r.fail_at("max", "region max must be >= min in every coordinate (coordinate " + std::to_string(k) + ")");
      region.level = r.required_number(level_key, Range::NonNegative);
      n.regions.push_back(region);
    }
  }
  return n;
}

// ---- latency --------------------------------------------------------------------------------

// Each latency kind and its required parameters, in the order the docs list them.
struct LatencyParam {
  const char* key;
  double field::LatencySpec::*member;
  Range range;
};
struct LatencyKind {
  const char* name;
  field::LatencySpec::Kind kind;
  std::vector<LatencyParam> params;
};

const std::vector<LatencyKind>& latency_kinds() {
  using K = field::LatencySpec::Kind;
  using L = field::LatencySpec;
  static const std::vector<LatencyKind> kinds = {
      {"none", K::None, {}},
      {"constant", K::Constant, {{"ms", &L::ms, Range::NonNegative}}},
      {"uniform", K::Uniform, {{"min_ms", &L::min_ms, Range::NonNegative}, {"max_ms", &L::max_ms, Range::NonNegative}}},
      {"normal", K::Normal, {{"mean_ms", &L::mean_ms, Range::NonNegative}, {"sd_ms", &L::sd_ms, Range::NonNegative}}},
      {"lognormal",
       K::LogNormal,
       {{"median_ms", &L::median_ms, Range::Positive}, {"sigma", &L::sigma, Range::NonNegative}}},
      {"pareto", K::Pareto, {{"scale_ms", &L::scale_ms, Range::Positive}, {"alpha", &L::alpha, Range::Positive}}},
  };
  return kinds;
}

field::LatencySpec parse_latency(const MapReader& m) {
  std::vector<std::string> names;
  for (const auto& k : latency_kinds()) names.emplace_back(k.name);
  const std::string name = m.choice("kind", "", names, "latency kind");
  const LatencyKind& kind = *std::find_if(latency_kinds().begin(), latency_kinds().end(),
                                          [&name](const LatencyKind& k) { return name == k.name; });
  std::vector<std::string> keys = {"kind", "steps", "drop", "cap_ms"};
  for (const auto& p : kind.params) keys.emplace_back(p.key);
  m.allow(keys);

  field::LatencySpec l;
  l.kind = kind.kind;
  for (const auto& p : kind.params) {
    l.*p.member = m.required_number(p.key, p.range);
    // The milliseconds of a delay (not the shape parameters sigma, alpha) a run can wait out.
    if (std::string(p.key).ends_with("_ms") || std::string(p.key) == "ms")
      l.*p.member = m.number_in(p.key, 0.0, 0.0, kMaxLatencyMs, p.range == Range::Positive);
  }
  if (l.kind == field::LatencySpec::Kind::Uniform && l.max_ms < l.min_ms) m.fail_at("max_ms", "must be >= min_ms");
  l.steps = m.unsigned_integer("steps", 0, 0, kMaxWindowSteps);
  l.drop_probability = m.number("drop", 0.0, Range::Probability);
  l.cap_ms = m.number_in("cap_ms", 0.0, 0.0, kMaxLatencyMs);
  return l;
}

// ---- agents, strategy, clock, stop ----------------------------------------------------------

AgentsSpec parse_agents(const MapReader& m, int dims) {
  m.allow({"count", "positions", "region", "max_step", "motion", "max_turn_rate", "external", "per_process"});
  AgentsSpec a;
  a.per_process = static_cast<int>(m.unsigned_integer("per_process", 1, 1, kMaxAgentsPerProcess));
  // The domain holds processes: with one agent each, kMaxAgents agents; packed, more.
  const std::uint64_t max_agents = a.per_process > 1 ? static_cast<std::uint64_t>(kMaxPackedAgents) : kMaxAgents;
  const auto too_many = [&](std::uint64_t c) {
    return c > max_agents ||
           agent_processes(static_cast<int>(std::min<std::uint64_t>(c, kMaxPackedAgents)), a.per_process) > kMaxAgents;
  };
  const std::string packed_limit = "at most " + std::to_string(kMaxPackedAgents) + " agents in at most " +
                                   std::to_string(kMaxAgents) + " processes of per_process " +
                                   std::to_string(a.per_process) + " agents (a DDS domain holds " +
                                   std::to_string(kMaxParticipantsPerDomain) + " participants)";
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
  a.motion = m.choice("motion", a.motion, {"single_integrator", "unicycle"}, "motion model");
  if (m.has("max_turn_rate") && a.motion != "unicycle") m.fail_at("max_turn_rate", "applies to motion: unicycle only");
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

// One parser per strategy type; a new type adds a row here and a member to StrategySpec.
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
    w.groups = m.choice("groups", "many", {"one", "many"}, "group policy") == "many" ? Groups::many : Groups::one;
  }
  w.switch_back = m.boolean("switch_back", individual_phase);
  w.mu = m.number("mu", w.mu, Range::Positive);
  if (w.mu <= 1.0) m.fail_at("mu", "must be > 1 (Alg. 6.2.1)");
  w.r_c = static_cast<int>(m.unsigned_integer("r_c", m.has("memory") ? w.memory : w.r_c, 0, kMaxWindowSteps));
  w.snr_memory =
      static_cast<int>(m.unsigned_integer("snr_memory", m.has("memory") ? w.memory : w.snr_memory, 0, kMaxWindowSteps));
  w.filter = m.choice("filter", w.filter, {"kalman", "hinf"}, "cooperative filter");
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
    const std::string variant =
        n.choice("variant", to_string(w.nmin.variant), {"all", "thesis", "exact"}, "N_min variant");
    w.nmin.variant = variant == "all"      ? NminVariant::all
                     : variant == "thesis" ? NminVariant::thesis
                                           : NminVariant::exact;
    w.nmin.p = n.number("p", w.nmin.p, Range::Probability);
    if (w.nmin.p <= 0.0 || w.nmin.p >= 1.0) n.fail_at("p", "must be in (0, 1)");
    w.nmin.epsilon = n.number("epsilon", w.nmin.epsilon, Range::NonNegative);
    w.nmin.m = n.number("m", w.nmin.m, Range::Positive);
    w.nmin.estimator =
        n.choice("estimator", to_string(w.nmin.estimator), {"detrended", "sample"}, "noise estimator") == "sample"
            ? NminNoise::sample
            : NminNoise::detrended;
    const std::string dz =
        n.choice("delta_z", to_string(w.nmin.delta_z), {"step_gradient", "reading_difference", "difference_rms"},
                 "estimate of |z(r_k+1) - z(r_k)|");
    w.nmin.delta_z = dz == "reading_difference" ? NminDeltaZ::reading_difference
                     : dz == "difference_rms"   ? NminDeltaZ::difference_rms
                                                : NminDeltaZ::step_gradient;
  }
}

void parse_switching(const MapReader& m, StrategySpec& s) { parse_switching_keys(m, s, true); }
void parse_cooperative(const MapReader& m, StrategySpec& s) { parse_switching_keys(m, s, false); }

void parse_fish(const MapReader& m, StrategySpec& s) {
  std::vector<std::string> keys = {"type", "k", "C", "kp", "spacing", "y_offset", "max_speed"};
  if (s.type == "fish_two") {
    keys.emplace_back("epsilon1");
    keys.emplace_back("epsilon_back");
  }
  if (s.type == "fish_rigid") keys.emplace_back("kd");
  m.allow(keys);
  FishSpec& f = s.fish;
  if (s.type == "fish_rigid") f.c = 0.0;  // eq. (85): C replaced by the perpendicular feedback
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
  const char* type;
  void (*parse)(const MapReader&, StrategySpec&);
};
constexpr StrategyParser kStrategies[] = {
    {"gradient", parse_gradient},           {"switching", parse_switching},
    {"cooperative", parse_cooperative},     {"fish_two", parse_fish},
    {"fish_nonrigid", parse_fish},          {"fish_rigid", parse_fish},
    {"track_bearing", parse_track_bearing}, {"surface_curve", parse_surface_curve},
};

StrategySpec parse_strategy(const MapReader& m) {
  std::vector<std::string> types;
  for (const auto& p : kStrategies) types.emplace_back(p.type);
  StrategySpec s;
  s.type = m.choice("type", s.type, types, "strategy type");
  for (const auto& p : kStrategies)
    if (s.type == p.type) p.parse(m, s);
  return s;
}

ClockSpec parse_clock(const MapReader& m) {
  m.allow({"mode", "dt", "rate_hz", "step_timeout_s"});
  ClockSpec c;
  c.lockstep = m.choice("mode", "lockstep", {"lockstep", "wallclock"}, "clock mode") == "lockstep";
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

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

// A copy of `n` without the marks of the text it was read from: an overridden value has no line
// in the file, so its errors name the key alone.
YAML::Node unmarked(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  YAML::Node out;
  if (n.IsSequence()) {
    out = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& e : n) out.push_back(unmarked(e));
  } else if (n.IsMap()) {
    out = YAML::Node(YAML::NodeType::Map);
    for (const auto& kv : n) out[kv.first.Scalar()] = unmarked(kv.second);
  }
  return out;
}

// Sets o.path in `root` to o.value (see Override).
void apply_override(YAML::Node& root, const Override& o) {
  const auto bad = [&o](const std::string& why) { return ScenarioError("--set", 0, o.path, why); };
  YAML::Node value;
  try {
    value = unmarked(YAML::Load(o.value));
  } catch (const YAML::Exception& e) {
    throw bad("the value '" + o.value + "' is not YAML: " + e.msg);
  }
  // Steps of the path: a key, or a key followed by [i] indexes.
  struct Step {
    std::string key;
    std::optional<std::size_t> index;
  };
  std::vector<Step> steps;
  std::string done;
  for (std::size_t at = 0; at <= o.path.size();) {
    const std::size_t dot = std::min(o.path.find('.', at), o.path.size());
    std::string part = o.path.substr(at, dot - at);
    at = dot + 1;
    const std::size_t open = part.find('[');
    const std::string key = part.substr(0, open);
    if (key.empty()) throw bad("expected KEY.PATH=VALUE with keys separated by dots");
    steps.push_back({key, std::nullopt});
    for (std::size_t p = open; p != std::string::npos; p = part.find('[', p + 1)) {
      const std::size_t close = part.find(']', p);
      const std::string digits = close == std::string::npos ? "" : part.substr(p + 1, close - p - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw bad("a list element is KEY[INDEX], e.g. faults[0]");
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (ec != std::errc() || end != digits.data() + digits.size())  // std::stoul threw out_of_range here
        throw bad("list index " + digits + " is too large");
      steps.push_back({"", index});
    }
  }
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& st = steps[k];
    const bool last = k + 1 == steps.size();
    YAML::Node next;
    if (st.index) {
      if (!cur.IsSequence() || *st.index >= cur.size())
        throw bad(done + " has no element " + std::to_string(*st.index) +
                  (cur.IsSequence() ? " (it has " + std::to_string(cur.size()) + ")" : " (it is not a list)"));
      done += "[" + std::to_string(*st.index) + "]";
      if (last) {
        cur[*st.index] = value;
        return;
      }
      next.reset(cur[*st.index]);
    } else {
      if (!cur.IsMap() && !cur.IsNull())
        throw bad((done.empty() ? std::string("the document") : done) + " is not a mapping of keys");
      done += (done.empty() ? "" : ".") + st.key;
      if (last) {
        cur[st.key] = value;
        return;
      }
      if (!cur[st.key]) cur[st.key] = YAML::Node(steps[k + 1].index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
      next.reset(cur[st.key]);
    }
    cur.reset(next);
  }
}

}  // namespace

const char* to_string(NminVariant v) {
  switch (v) {
    case NminVariant::all: return "all";
    case NminVariant::thesis: return "thesis";
    case NminVariant::exact: return "exact";
  }
  return "?";
}
const char* to_string(NminNoise e) { return e == NminNoise::sample ? "sample" : "detrended"; }
const char* to_string(NminDeltaZ d) {
  switch (d) {
    case NminDeltaZ::step_gradient: return "step_gradient";
    case NminDeltaZ::reading_difference: return "reading_difference";
    case NminDeltaZ::difference_rms: return "difference_rms";
  }
  return "?";
}

std::vector<std::string> strategy_types() {
  std::vector<std::string> out;
  for (const auto& p : kStrategies) out.emplace_back(p.type);
  return out;
}

ScenarioError::ScenarioError(std::string file, int line, std::string key, std::string message)
    : std::runtime_error(format_error(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      message_(std::move(message)) {}

namespace {
std::string joined_what(const std::vector<ScenarioError>& errors) {
  std::string out;
  for (const auto& e : errors) out += (out.empty() ? "" : "\n") + std::string(e.what());
  return out;
}
}  // namespace

ScenarioError::ScenarioError(const std::vector<ScenarioError>& errors)
    : std::runtime_error(joined_what(errors)),
      file_(errors.at(0).file()),
      line_(errors.at(0).line()),
      key_(errors.at(0).key()),
      message_(errors.at(0).message()),
      all_(errors) {}

std::vector<ScenarioError> ScenarioError::errors() const {
  return all_.empty() ? std::vector<ScenarioError>{*this} : all_;
}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set", 0, "", "expected KEY.PATH=VALUE (e.g. stop.max_steps=50), got '" + text + "'");
  return Override{text.substr(0, eq), text.substr(eq + 1)};
}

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
  detail::Errors errors;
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
  std::string kind;
  if (const YAML::Node f = top.node("field"); f.IsMap())
    for (const auto& kv : f)
      if (kv.first.Scalar() == "kind" && kv.second.IsScalar()) kind = kv.second.Scalar();
  const auto kinds = field::field_kinds();
  const bool kind_known = std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
  const int dims = dims_of(kind);
  if (top.has("noise")) errors.collect([&] { s.world.noise = parse_noise(top.map("noise"), dims); });
  if (top.has("latency")) errors.collect([&] { s.world.latency = parse_latency(top.map("latency")); });
  const bool agents_ok = kind_known && errors.collect([&] { s.agents = parse_agents(top.map("agents"), dims); });
  if (top.has("strategy"))
    errors.collect([&] {
      const MapReader st = top.map("strategy");
      s.strategy = parse_strategy(st);
      if (!agents_ok) return;  // the checks below are about the agents
      const std::string& t = s.strategy.type;
      if (t == "fish_two" && s.agents.count != 2)
        st.fail_at("type", "fish_two needs exactly 2 agents (agents.count is " + std::to_string(s.agents.count) + ")");
      if ((t == "fish_nonrigid" || t == "fish_rigid") && s.agents.count < 2)
        st.fail_at("type", t + " needs at least 2 agents");
      if (t == "cooperative" && s.agents.count < 3)
        st.fail_at("type", "a cooperative 2D group needs at least 3 agents ([z, grad z] observable)");
      if (t == "track_bearing") {
        const int g = s.strategy.track.group_size;
        if (s.agents.count < 2 || s.agents.count % g != 0)
          st.fail_at("group_size", "agents.count (" + std::to_string(s.agents.count) +
                                       ") must be a positive multiple of group_size (" + std::to_string(g) + ")");
        const int groups = s.agents.count / g, targets = static_cast<int>(s.strategy.track.targets.size());
        if (groups < targets)
          st.fail_at("targets", std::to_string(targets) + " targets for " + std::to_string(groups) +
                                    " groups: every target needs a group (group g tracks target g mod " +
                                    std::to_string(targets) + ")");
        if (s.strategy.track.merge && groups <= targets)
          st.fail_at("merge", "merging needs two groups on one target (" + std::to_string(groups) + " groups for " +
                                  std::to_string(targets) + (targets == 1 ? " target)" : " targets)"));
      }
      if (t == "surface_curve") {
        if (dims != 3) st.fail_at("type", "surface_curve needs a 3D field (cylinder3d or ellipsoid3d)");
        if (s.agents.count < 6)
          st.fail_at("type",
                     "surface_curve needs N >= 6 agents (Prop. 7.2.4: N - 3 >= 3 in-plane agents); agents.count is " +
                         std::to_string(s.agents.count));
        if (s.agents.count == 7 && s.strategy.surface.symmetric)
          st.fail_at("type",
                     "7 agents in the symmetric Fig. 38 layout violate condition (138) (Prop. 7.2.4); "
                     "use 6 or >= 8, or symmetric: false");
      }
    });
  if (top.has("clock")) errors.collect([&] { s.clock = parse_clock(top.map("clock")); });
  if (s.strategy.type == "track_bearing") {  // the world moves the target and hands out its bearings
    const TrackSpec& t = s.strategy.track;
    for (const TargetSpec& ts : t.targets)
      s.world.targets.push_back(
          field::MovingTarget{ts.position.head<2>(), ts.velocity.head<2>(), ts.turn_rate, t.sigma_w, s.clock.dt});
  }
  if (top.has("stop")) errors.collect([&] { s.stop = parse_stop(top.map("stop")); });
  s.on_agent_exit = top.choice("on_agent_exit", s.on_agent_exit, {"continue", "abort"}, "on_agent_exit policy");
  s.security = top.choice("security", "plain", {"plain", "secure"}, "security mode") == "secure" ? Security::secure
                                                                                                 : Security::plain;
  if (top.has("dds"))
    errors.collect([&] {
      const MapReader d = top.map("dds");
      d.allow({"naming"});
      s.dds.naming =
          d.choice("naming", "swarm", {"swarm", "ros2"}, "DDS naming") == "ros2" ? DdsNaming::ros2 : DdsNaming::swarm;
    });
  if (agents_ok) errors.collect([&] { detail::parse_faults_section(top, s); });  // agent ids are checked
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

Scenario load_scenario_file(const std::string& path, const std::vector<Override>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path, overrides);
}

bool AgentsSpec::is_external(int id) const { return std::binary_search(external.begin(), external.end(), id); }

std::vector<Vec3> start_positions(const Scenario& s, int count) {
  if (count < 1) throw ScenarioError(s.source_path, 0, "agents.count", "need at least one agent");
  std::vector<Vec3> out;
  if (!s.agents.positions.empty()) {
    if (static_cast<std::size_t>(count) > s.agents.positions.size())
      throw ScenarioError(
          s.source_path, 0, "agents.positions",
          std::to_string(count) + " agents but only " + std::to_string(s.agents.positions.size()) + " positions given");
    out.assign(s.agents.positions.begin(), s.agents.positions.begin() + count);
    return out;
  }
  constexpr std::uint64_t kStartStream = 0x5354415254ULL;  // "START"
  for (int i = 0; i < count; ++i) {
    Rng rng(derive_seed(s.seed, {kStartStream, static_cast<std::uint64_t>(i)}));
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(s.agents.region_min[k], s.agents.region_max[k]);
    out.push_back(p);
  }
  return out;
}

std::vector<ShippedScenario> list_scenarios(const std::string& dir) {
  std::vector<ShippedScenario> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    ShippedScenario sc;
    sc.name = e.path().stem().string();
    sc.path = e.path().string();
    try {
      const YAML::Node n = YAML::LoadFile(sc.path);
      if (n.IsMap() && n["description"] && n["description"].IsScalar()) {
        const std::string d = n["description"].Scalar();
        sc.description = d.substr(0, d.find('\n'));
      }
    } catch (const std::exception& ex) {
      sc.description = std::string("(unreadable: ") + ex.what() + ")";
    }
    out.push_back(std::move(sc));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::string resolve_scenario(const std::string& name_or_path, const std::string& dir) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  std::vector<std::string> tried = {name_or_path};
  const bool plain_name = name_or_path.find('/') == std::string::npos;
  if (plain_name && !name_or_path.empty()) {
    const std::string file = fs::path(name_or_path).extension() == ".yaml" ? name_or_path : name_or_path + ".yaml";
    const std::string candidate = (fs::path(dir) / file).string();
    if (fs::is_regular_file(candidate, ec)) return candidate;
    tried.push_back(candidate);
  }
  std::vector<std::string> names;
  for (const auto& s : list_scenarios(dir)) names.push_back(s.name);
  std::string msg = "no such scenario (tried: " + detail::join(tried) + ")";
  const std::string near = detail::nearest(name_or_path, names);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  msg += names.empty() ? "; no scenarios in " + dir : "; shipped: " + detail::join(names);
  throw ScenarioError(name_or_path, 0, "", msg);
}

}  // namespace swarm::scenario
