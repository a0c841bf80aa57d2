#include "swarm/wire/ingress.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace swarm::wire {

const char* to_string(Reason r) {
  switch (r) {
    case Reason::accepted: return "accepted";
    case Reason::outsider: return "outsider";
    case Reason::wrong_writer: return "wrong_writer";
    case Reason::non_finite: return "non_finite";
    case Reason::agent_out_of_range: return "agent_out_of_range";
    case Reason::step_out_of_window: return "step_out_of_window";
    case Reason::stale_or_future_incarnation: return "stale_or_future_incarnation";
    case Reason::sequence: return "sequence";
    case Reason::oversized: return "oversized";
    case Reason::bad_enum: return "bad_enum";
    case Reason::inconsistent_sizes: return "inconsistent_sizes";
    case Reason::not_member: return "not_member";
    case Reason::bad_text: return "bad_text";
  }
  return "unknown";
}

const char* to_string(Role r) {
  switch (r) {
    case Role::outsider: return "outsider";
    case Role::agent: return "agent";
    case Role::coordinator: return "coordinator";
    case Role::field_service: return "field_service";
    case Role::recorder: return "recorder";
    case Role::launcher: return "launcher";
    case Role::tool: return "tool";
  }
  return "unknown";
}

namespace {
// "N" after a prefix: decimal, no sign, no leading zero (so one id has one spelling), < 2^32.
bool parse_id(std::string_view s, msg::AgentId& out) {
  if (s.empty() || s.size() > 10 || (s.size() > 1 && s[0] == '0')) return false;
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v > 0xFFFFFFFFull) return false;
  out = static_cast<msg::AgentId>(v);
  return true;
}
}  // namespace

Writer parse_identity(std::string_view id) {
  if (id == "field_service") return {Role::field_service, 0};
  if (id == "recorder") return {Role::recorder, 0};
  if (id == "launcher") return {Role::launcher, 0};
  if (id == "tool") return {Role::tool, 0};
  if (id.starts_with("tool-") && id.size() > 5 && id.size() <= 64) return {Role::tool, 0};
  msg::AgentId n = 0;
  if (id.starts_with("agent-") && parse_id(id.substr(6), n)) return {Role::agent, n};
  if (id.starts_with("coordinator-") && parse_id(id.substr(12), n)) return {Role::coordinator, n};
  return {};
}

std::string identity_of(const Writer& w) {
  switch (w.role) {
    case Role::outsider: return {};
    case Role::agent: return "agent-" + std::to_string(w.agent);
    case Role::coordinator: return "coordinator-" + std::to_string(w.agent);
    case Role::field_service: return "field_service";
    case Role::recorder: return "recorder";
    case Role::launcher: return "launcher";
    case Role::tool: return "tool";
  }
  return {};
}

Context::Context(std::uint32_t agents_, msg::Step max_steps_)
    : agents(agents_), max_steps(max_steps_), incarnation(agents_, 0) {}

namespace {
// a + b, at most 2^64 - 1: a window beyond a step near 2^64 (a forged clock's) must not wrap
// round to a small one that rejects every sample after it.
msg::Step plus(msg::Step a, msg::Step b) {
  return a > std::numeric_limits<msg::Step>::max() - b ? std::numeric_limits<msg::Step>::max() : a + b;
}
}  // namespace

bool Context::step_ok(msg::Step s) const {
  const msg::Step ahead = limits.step_ahead;
  if (max_steps > 0 && s > plus(max_steps, ahead)) return false;
  if (step_known && lockstep && s > plus(step, ahead)) return false;
  return true;
}

void Context::advance(msg::Step s, bool lockstep_clock) {
  if (!step_known || s > step) step = s;
  step_known = true;
  lockstep = lockstep_clock;
}

namespace {
// ---- building blocks ---------------------------------------------------------------------------
bool fin(double v, const Limits& l) { return std::isfinite(v) && std::fabs(v) <= l.max_abs; }
// Times are wall-clock seconds since the epoch (1.7e9 and growing) in wall-clock runs: finite only.
bool time_ok(double t) { return std::isfinite(t); }
bool fin(const Vec3& v, const Limits& l) { return fin(v.x(), l) && fin(v.y(), l) && fin(v.z(), l); }
bool fin(const std::vector<double>& v, const Limits& l) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return fin(x, l); });
}
bool agent_ok(msg::AgentId a, const Context& c) { return c.agents == 0 || a < c.agents; }
bool agents_ok(const std::vector<msg::AgentId>& v, const Context& c) {
  return std::all_of(v.begin(), v.end(), [&](msg::AgentId a) { return agent_ok(a, c); });
}
// A list of agents is at most the run's agents long (a member list, recipients).
bool count_ok(std::size_t n, const Context& c) { return c.agents == 0 ? n <= 100000 : n <= c.agents; }
bool mode_ok(msg::Mode m) {
  const auto v = static_cast<std::int32_t>(m);
  return v >= static_cast<std::int32_t>(msg::Mode::Starting) && v <= static_cast<std::int32_t>(msg::Mode::Requesting);
}
bool kind_ok(msg::GroupMsgKind k) {
  const auto v = static_cast<std::int32_t>(k);
  return v >= static_cast<std::int32_t>(msg::GroupMsgKind::Request) &&
         v <= static_cast<std::int32_t>(msg::GroupMsgKind::Merge);
}
bool text_ok(const std::string& s, const Limits& l) { return s.size() <= l.max_text; }
// Valid UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool utf8_ok(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* end = p + s.size();
  while (p < end) {
    const unsigned c = *p;
    if (c < 0x80) {
      ++p;
      continue;
    }
    int n = 0;
    unsigned cp = 0;
    if ((c & 0xE0) == 0xC0) {
      n = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3;
      cp = c & 0x07;
    } else
      return false;
    if (end - p <= n) return false;
    for (int i = 1; i <= n; ++i) {
      if ((p[i] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i] & 0x3F);
    }
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    p += n + 1;
  }
  return true;
}
template <typename... S>
bool texts_ok(const S&... s) {
  return (utf8_ok(s) && ...);
}

// The agent a writer speaks for, when it speaks for one (agent-N, coordinator-N).
bool speaks_for(const Writer& w, msg::AgentId a, bool coordinator_too) {
  if (w.role == Role::agent) return w.agent == a;
  if (w.role == Role::coordinator) return coordinator_too && w.agent == a;
  return false;
}
bool is_agent_side(const Writer& w) { return w.role == Role::agent || w.role == Role::coordinator; }

// A writer may claim to be agent `a` (the id field of its sample) only if it is agent a's
// process (or, for the group topics and presence, its group service).
Reason writer_is(const Publication& pub, msg::AgentId a, bool coordinator_too) {
  if (pub.writer.role == Role::outsider) return Reason::outsider;
  return speaks_for(pub.writer, a, coordinator_too) ? Reason::accepted : Reason::wrong_writer;
}

// One process carries one incarnation; a new process of an agent comes back with a higher one
// (fault runs restart agents with --incarnation n+1), never a lower one, and never absurdly far.
Reason incarnation_ok(msg::AgentId a, std::uint32_t inc, const Publication& pub, const Context& c) {
  if (pub.has_incarnation) return inc == pub.incarnation ? Reason::accepted : Reason::stale_or_future_incarnation;
  const std::uint32_t newest = c.newest_incarnation(a);
  if (inc < newest) return Reason::stale_or_future_incarnation;
  if (inc - newest > c.limits.incarnation_ahead) return Reason::stale_or_future_incarnation;
  return Reason::accepted;
}

// A counter advances by at most seq_jump per sample of one publication (the first: at most
// seq_jump from 0). Going back is not rejected: a delayed sample (fault runs) arrives late, and
// the logic treats it as a duplicate.
bool counter_ok(std::uint64_t counter, std::uint64_t last, bool has_last, const Limits& l) {
  const std::uint64_t base = has_last ? last : 0;
  return counter <= base || counter - base <= l.seq_jump;
}

Reason pose_common(const msg::Pose& m, const Publication& pub, const Context& c, bool coordinator_too) {
  if (const Reason r = writer_is(pub, m.agent_id, coordinator_too); r != Reason::accepted) return r;
  if (!agent_ok(m.agent_id, c)) return Reason::agent_out_of_range;
  if (!mode_ok(m.mode)) return Reason::bad_enum;
  if (!time_ok(m.time_s) || !fin(m.position, c.limits) || !fin(m.velocity, c.limits) || !fin(m.heading, c.limits))
    return Reason::non_finite;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  return incarnation_ok(m.agent_id, m.incarnation, pub, c);
}
}  // namespace

// ---- per topic ---------------------------------------------------------------------------------
// swarm/pose: agent N's own process, every step.
Reason check(const msg::Pose& m, const Publication& pub, const Context& c) { return pose_common(m, pub, c, false); }

// swarm/presence: agent N's pose at a lower rate, from its group service (in the agent's process
// or a coordinator-N process of its own).
Reason check_presence(const msg::Pose& m, const Publication& pub, const Context& c) {
  return pose_common(m, pub, c, true);
}

// swarm/reading: the field service only, to an agent of the run.
Reason check(const msg::Reading& m, const Publication& pub, const Context& c) {
  if (pub.writer.role == Role::outsider) return Reason::outsider;
  if (pub.writer.role != Role::field_service) return Reason::wrong_writer;
  if (!agent_ok(m.agent_id, c)) return Reason::agent_out_of_range;
  if (m.bearings.size() > c.limits.max_bearings) return Reason::oversized;
  if (!fin(m.position, c.limits) || !fin(m.value, c.limits) || !fin(m.bearings, c.limits) || !time_ok(m.taken_time_s) ||
      !time_ok(m.delivered_time_s) || !fin(m.latency_ms, c.limits))
    return Reason::non_finite;
  if (m.deliver_step < m.step || m.deliver_step - m.step > c.limits.latency_steps) return Reason::step_out_of_window;
  if (!c.step_ok(m.step) || !c.step_ok(m.deliver_step)) return Reason::step_out_of_window;
  if (m.incarnation > c.newest_incarnation(m.agent_id) + c.limits.incarnation_ahead)
    return Reason::stale_or_future_incarnation;
  return Reason::accepted;
}

// swarm/measurement: agent N's own process.
Reason check(const msg::Measurement& m, const Publication& pub, const Context& c) {
  if (const Reason r = writer_is(pub, m.agent_id, false); r != Reason::accepted) return r;
  if (!agent_ok(m.agent_id, c)) return Reason::agent_out_of_range;
  if (m.bearings.size() > c.limits.max_bearings) return Reason::oversized;
  if (!fin(m.position, c.limits) || !fin(m.value, c.limits) || !fin(m.noise_variance, c.limits) ||
      !fin(m.bearings, c.limits))
    return Reason::non_finite;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  return Reason::accepted;
}

// swarm/clock: the field service only; a lock-step clock moves forward by a few steps at most.
Reason check(const msg::Clock& m, const Publication& pub, const Context& c) {
  if (pub.writer.role == Role::outsider) return Reason::outsider;
  if (pub.writer.role != Role::field_service) return Reason::wrong_writer;
  if (!text_ok(m.reason, c.limits)) return Reason::oversized;
  if (!texts_ok(m.reason)) return Reason::bad_text;
  if (!time_ok(m.time_s) || !fin(m.dt, c.limits) || m.dt < 0.0) return Reason::non_finite;
  if (c.agents > 0 && m.live_agents > c.agents) return Reason::agent_out_of_range;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  if (c.step_known && m.lockstep && m.step > plus(c.step, c.limits.clock_jump)) return Reason::step_out_of_window;
  return Reason::accepted;
}

// swarm/group/msg: agent N (or its group service) as `sender`; seq = (incarnation << 32) | counter.
Reason check(const msg::GroupMessage& m, const Publication& pub, const Context& c) {
  if (const Reason r = writer_is(pub, m.sender, true); r != Reason::accepted) return r;
  if (!agent_ok(m.sender, c)) return Reason::agent_out_of_range;
  if (!kind_ok(m.kind)) return Reason::bad_enum;
  if (!text_ok(m.reason, c.limits) || !count_ok(m.recipients.size(), c) || !count_ok(m.members.size(), c))
    return Reason::oversized;
  if (!texts_ok(m.reason)) return Reason::bad_text;
  if (!agents_ok(m.recipients, c) || !agents_ok(m.members, c)) return Reason::agent_out_of_range;
  if (c.agents > 0 && m.n_min > c.agents) return Reason::agent_out_of_range;
  // request_id = (requester << 32) | counter: the requester is an agent of the run.
  if (m.request_id != 0 && !agent_ok(static_cast<msg::AgentId>(m.request_id >> 32), c))
    return Reason::agent_out_of_range;
  if (!time_ok(m.time_s)) return Reason::non_finite;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  const auto inc = static_cast<std::uint32_t>(m.seq >> 32);
  const std::uint64_t counter = m.seq & 0xFFFFFFFFull;
  if (pub.has_seq) {
    if (inc != static_cast<std::uint32_t>(pub.seq >> 32)) return Reason::sequence;
    if (!counter_ok(counter, pub.seq & 0xFFFFFFFFull, true, c.limits)) return Reason::sequence;
  } else {
    if (inc < c.newest_incarnation(m.sender) || inc - c.newest_incarnation(m.sender) > c.limits.incarnation_ahead)
      return Reason::sequence;
    if (!counter_ok(counter, 0, false, c.limits)) return Reason::sequence;
  }
  return Reason::accepted;
}

// swarm/group/state: announced by a member of the group, naming a member as its estimator.
Reason check(const msg::GroupState& m, const Publication& pub, const Context& c) {
  if (pub.writer.role == Role::outsider) return Reason::outsider;
  if (!is_agent_side(pub.writer)) return Reason::wrong_writer;
  if (!agent_ok(pub.writer.agent, c)) return Reason::agent_out_of_range;
  if (!text_ok(m.change, c.limits) || !text_ok(m.reason, c.limits) || !count_ok(m.members.size(), c))
    return Reason::oversized;
  if (!texts_ok(m.change, m.reason)) return Reason::bad_text;
  if (!agents_ok(m.members, c) || !agent_ok(m.estimator_id, c)) return Reason::agent_out_of_range;
  if (c.agents > 0 && m.n_min > c.agents) return Reason::agent_out_of_range;
  if (!c.step_ok(m.step) || !c.step_ok(m.formed_step)) return Reason::step_out_of_window;
  if (!m.members.empty()) {
    const auto has = [&](msg::AgentId a) {
      return std::find(m.members.begin(), m.members.end(), a) != m.members.end();
    };
    if (!has(pub.writer.agent) || !has(m.estimator_id)) return Reason::not_member;
  }
  return Reason::accepted;
}

// swarm/group/estimate: the estimator's own process; its filter state is well formed.
Reason check(const msg::GroupEstimate& m, const Publication& pub, const Context& c) {
  if (const Reason r = writer_is(pub, m.estimator_id, false); r != Reason::accepted) return r;
  if (!agent_ok(m.estimator_id, c)) return Reason::agent_out_of_range;
  const Limits& l = c.limits;
  if (m.state.size() > l.max_state || m.covariance.size() > l.max_state * l.max_state || m.hessian.size() > 9 ||
      !count_ok(m.targets.size(), c) || !text_ok(m.filter, l))
    return Reason::oversized;
  if (!texts_ok(m.filter)) return Reason::bad_text;
  // The covariance is k x k over the first k <= dim(state) entries of the state (the group
  // filter: 3 of 3; tracking: 4 of 4; the level-surface filter: 4 of 10), or absent with it.
  const auto k = static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(m.covariance.size()))));
  if (k * k != m.covariance.size() || k > m.state.size()) return Reason::inconsistent_sizes;
  if (m.hessian.size() != 0 && m.hessian.size() != 4 && m.hessian.size() != 9) return Reason::inconsistent_sizes;
  if (!fin(m.center, l) || !fin(m.value, l) || !fin(m.gradient, l) || !fin(m.state, l) || !fin(m.covariance, l) ||
      !fin(m.hessian, l) || !fin(m.snr, l))
    return Reason::non_finite;
  for (const auto& t : m.targets) {
    if (!agent_ok(t.agent_id, c)) return Reason::agent_out_of_range;
    if (!fin(t.position, l)) return Reason::non_finite;
  }
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  if (!m.targets.empty() && std::none_of(m.targets.begin(), m.targets.end(),
                                         [&](const msg::FormationTarget& t) { return t.agent_id == m.estimator_id; }))
    return Reason::not_member;
  return Reason::accepted;
}

// swarm/switch: agent N's own process.
Reason check(const msg::SwitchRequest& m, const Publication& pub, const Context& c) {
  if (const Reason r = writer_is(pub, m.agent_id, false); r != Reason::accepted) return r;
  if (!agent_ok(m.agent_id, c)) return Reason::agent_out_of_range;
  if (!mode_ok(m.from) || !mode_ok(m.to)) return Reason::bad_enum;
  if (!text_ok(m.reason, c.limits)) return Reason::oversized;
  if (!texts_ok(m.reason)) return Reason::bad_text;
  if (c.agents > 0 && m.n_min > c.agents) return Reason::agent_out_of_range;
  if (!fin(m.position, c.limits)) return Reason::non_finite;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  return Reason::accepted;
}

// swarm/event: any swarm process, under its own source id.
Reason check(const msg::Event& m, const Publication& pub, const Context& c) {
  const Writer& w = pub.writer;
  std::uint32_t source = 0;
  switch (w.role) {
    case Role::outsider: return Reason::outsider;
    case Role::agent:
    case Role::coordinator: source = agent_source(w.agent); break;
    case Role::field_service: source = kFieldServiceSource; break;
    case Role::launcher: source = kLauncherSource; break;
    case Role::recorder: source = kRecorderSource; break;
    case Role::tool: source = kToolSource; break;
  }
  // A tool (a probe, another vendor's program) may pick its source id, but not one of the run's
  // processes' (0 the field service, 1..agents the agents, the launcher's, the recorder's).
  const bool tool_source_ok = w.role == Role::tool && m.source_id != kFieldServiceSource &&
                              m.source_id != kLauncherSource && m.source_id != kRecorderSource &&
                              (c.agents == 0 ? m.source_id > 0xFFFF : m.source_id > c.agents);
  if (m.source_id != source && !tool_source_ok) return Reason::wrong_writer;
  if (is_agent_side(w) && !agent_ok(w.agent, c)) return Reason::agent_out_of_range;
  if (!text_ok(m.component, c.limits) || !text_ok(m.kind, c.limits) || m.detail.size() > c.limits.max_detail)
    return Reason::oversized;
  if (!texts_ok(m.component, m.kind, m.detail)) return Reason::bad_text;
  if (m.severity < 0 || m.severity > 2) return Reason::bad_enum;
  if (!time_ok(m.time_s)) return Reason::non_finite;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  if (!counter_ok(m.seq, pub.seq, pub.has_seq, c.limits)) return Reason::sequence;
  return Reason::accepted;
}

// swarm/target: the field service only (ground truth of the run's targets).
Reason check(const msg::TargetState& m, const Publication& pub, const Context& c) {
  if (pub.writer.role == Role::outsider) return Reason::outsider;
  if (pub.writer.role != Role::field_service) return Reason::wrong_writer;
  if (m.target_id >= c.limits.max_targets) return Reason::agent_out_of_range;
  if (!fin(m.position, c.limits) || !fin(m.velocity, c.limits)) return Reason::non_finite;
  if (!c.step_ok(m.step)) return Reason::step_out_of_window;
  return Reason::accepted;
}

// swarm/report: any swarm process, about itself (its process name is its identity, or for the
// launcher "launcher").
Reason check(const msg::PublisherReport& m, const Publication& pub, const Context& c) {
  if (pub.writer.role == Role::outsider) return Reason::outsider;
  if (!text_ok(m.process, c.limits) || m.counts.size() > c.limits.max_topics) return Reason::oversized;
  for (const auto& t : m.counts)
    if (!text_ok(t.topic, c.limits)) return Reason::oversized;
  if (!texts_ok(m.process)) return Reason::bad_text;
  for (const auto& t : m.counts)
    if (!texts_ok(t.topic)) return Reason::bad_text;
  // A tool reports under a name of its own, never a swarm process's.
  const Writer named = parse_identity(m.process);
  if (pub.writer.role == Role::tool ? (named.role != Role::outsider && named.role != Role::tool) : named != pub.writer)
    return Reason::wrong_writer;
  if (is_agent_side(pub.writer) && !agent_ok(pub.writer.agent, c)) return Reason::agent_out_of_range;
  return Reason::accepted;
}

// ---- note ----------------------------------------------------------------------------------------
void note(const msg::Pose& m, Publication& pub, Context& c) {
  pub.has_incarnation = true;
  pub.incarnation = m.incarnation;
  if (m.agent_id < c.incarnation.size() && m.incarnation > c.incarnation[m.agent_id])
    c.incarnation[m.agent_id] = m.incarnation;
}

void note(const msg::Clock& m, Publication&, Context& c) { c.advance(m.step, m.lockstep); }

void note(const msg::GroupMessage& m, Publication& pub, Context& c) {
  if (!pub.has_seq || (m.seq & 0xFFFFFFFFull) > (pub.seq & 0xFFFFFFFFull)) pub.seq = m.seq;
  pub.has_seq = true;
  const auto inc = static_cast<std::uint32_t>(m.seq >> 32);
  if (m.sender < c.incarnation.size() && inc > c.incarnation[m.sender]) c.incarnation[m.sender] = inc;
}

void note(const msg::Event& m, Publication& pub, Context&) {
  if (!pub.has_seq || m.seq > pub.seq) pub.seq = m.seq;
  pub.has_seq = true;
}

// ---- Rejections ----------------------------------------------------------------------------------
bool Rejections::add(std::string_view topic, std::string_view writer, Reason reason) {
  bool fresh = true;
  for (auto& rc : counts_) {
    if (rc.writer == writer && rc.reason == reason) {
      fresh = false;
      if (rc.topic == topic) {
        ++rc.count;
        return false;
      }
    }
  }
  if (counts_.size() >= kMaxRejectionRows) {
    // A flood of writers with new identities: the rest are counted together (and reported once).
    for (auto& rc : counts_)
      if (rc.writer == kOtherWriters && rc.reason == reason && rc.topic == topic) {
        ++rc.count;
        return false;
      }
    counts_.push_back(RejectionCount{std::string(topic), kOtherWriters, reason, 1});
    return false;
  }
  counts_.push_back(RejectionCount{std::string(topic), std::string(writer), reason, 1});
  return fresh;
}

std::uint64_t Rejections::total() const {
  std::uint64_t n = 0;
  for (const auto& rc : counts_) n += rc.count;
  return n;
}

}  // namespace swarm::wire
