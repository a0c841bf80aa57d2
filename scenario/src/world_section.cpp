// The scenario's world: `field`, `noise` and `latency` (docs/SCENARIOS.md). Private to swarm_scenario.
#include <algorithm>

#include "sections.hpp"

namespace swarm::scenario::detail {

// ---- field ----------------------------------------------------------------------------------

field::FieldSpec parse_field(const MapReader& m) {
  using K = field::FieldKind;
  const K kind = *field::parse_field_kind(m.choice("kind", "", field::field_kinds(), "field kind"));
  field::FieldSpec f = field::default_field_spec(kind);
  const int d = field::dims_of(kind);
  if (kind == K::bowl) {
    m.allow({"kind", "center", "weights", "offset"});
    f.center = m.point("center", f.center, d);
    f.weights = m.point("weights", f.weights, d);
    if (f.weights.x() < 0 || f.weights.y() < 0) m.fail_at("weights", "weights must be >= 0");
    f.offset = m.number("offset", f.offset);
  } else if (kind == K::light) {
    m.allow({"kind", "source", "scale", "max"});
    f.light_source = m.point("source", f.light_source, d);
    f.scale = m.number("scale", f.scale, Range::Positive);
    f.max_reading = m.number("max", f.max_reading, Range::Positive);
  } else if (kind == K::plume) {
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
  } else if (kind == K::cylinder3d) {
    m.allow({"kind", "center", "radius", "level"});
    f.center = m.point("center", f.center, d);
    f.radius = m.number("radius", f.radius, Range::Positive);
    f.level = m.number("level", f.level, Range::Positive);
  } else if (kind == K::ellipsoid3d) {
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

namespace {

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

}  // namespace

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

}  // namespace swarm::scenario::detail
