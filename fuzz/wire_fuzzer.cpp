// libFuzzer target: the ingress check of every topic (swarm_wire, ingress.hpp) on what a hostile
// peer can send: serialized samples (CDR bytes, decoded by Cyclone's deserialiser and swarm_dds's
// conversion: wire_codec.hpp) from writers announcing any identity, in sequences that build up
// the state the checks keep (each publication's incarnation and sequence numbers, the run's step).
//
// Input (wire_input.hpp): a run header (agent count, step limit, an optional first clock), then
// records of (topic, publication slot, identity of that slot's writer, CDR bytes).
//
// What must hold (docs/SECURITY.md, "Fuzzing"): no crash, leak, UB or hang; and for every sample
// the check accepts: a swarm writer allowed to write it under its id, finite numbers within
// Limits::max_abs (times: finite), agent and target ids inside the run, steps inside the window of the current
// step, enums inside their types, strings and sequences within their bounds, consistent filter
// sizes; an accepted sample encodes and decodes to itself and is accepted again by the same check.
// The current step is always inside its own window.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "swarm/wire/ingress.hpp"
#include "wire_codec.hpp"
#include "wire_input.hpp"

namespace {

using namespace swarm;
using wire::Reason;
using wire::Role;

[[noreturn]] void broken(const char* topic, const char* what) {
  std::fprintf(stderr, "wire fuzzer: %s: invariant broken: %s\n", topic, what);
  std::abort();
}

struct Verifier {
  const char* topic;
  const wire::Context& ctx;
  const wire::Publication& pub;

  void require(bool ok, const char* what) const {
    if (!ok) broken(topic, what);
  }
  void number(double v) const { require(std::isfinite(v) && std::fabs(v) <= ctx.limits.max_abs, "finite number"); }
  void number(const Vec3& v) const { number(v.x()), number(v.y()), number(v.z()); }
  // Times are wall-clock seconds in wall-clock runs (1.7e9 and growing): finite, not bounded.
  void time(double t) const { require(std::isfinite(t), "finite time"); }
  void numbers(const std::vector<double>& v, std::size_t bound) const {
    require(v.size() <= bound, "sequence within its bound");
    for (const double x : v) number(x);
  }
  void agent(msg::AgentId a) const { require(ctx.agents == 0 || a < ctx.agents, "agent id inside the run"); }
  void agents(const std::vector<msg::AgentId>& v) const {
    require(v.size() <= (ctx.agents == 0 ? 100000u : ctx.agents), "agent list within the run's size");
    for (const auto a : v) agent(a);
  }
  void text(const std::string& s) const { require(s.size() <= ctx.limits.max_text, "string within its bound"); }
  void step(msg::Step s) const {
    // In 128 bits: a window computed with a wrapped sum would be no window.
    const auto ahead = static_cast<unsigned __int128>(ctx.limits.step_ahead);
    if (ctx.step_known && ctx.lockstep) require(s <= ctx.step + ahead, "step inside the window of the current step");
    if (ctx.max_steps > 0) require(s <= ctx.max_steps + ahead, "step inside the run's steps");
  }
  void mode(msg::Mode m) const {
    const auto v = static_cast<std::int32_t>(m);
    require(v >= 0 && v <= static_cast<std::int32_t>(msg::Mode::Requesting), "mode inside its enum");
  }
  // The writer is agent `a`'s own process (or, with coordinator, its group service).
  void written_by_agent(msg::AgentId a, bool coordinator) const {
    const bool ok = (pub.writer.role == Role::agent || (coordinator && pub.writer.role == Role::coordinator)) &&
                    pub.writer.agent == a;
    require(ok, "written by the agent it names");
  }
  void written_by_field_service() const {
    require(pub.writer.role == Role::field_service, "written by the field service");
  }
};

void verify(const msg::Pose& m, const Verifier& v, bool presence) {
  v.written_by_agent(m.agent_id, presence);
  v.agent(m.agent_id);
  v.mode(m.mode);
  v.time(m.time_s), v.number(m.position), v.number(m.velocity), v.number(m.heading);
  v.step(m.step);
  // One incarnation per process; a new process of an agent comes back with a newer one, not far
  // beyond. (A known process keeps its incarnation after a newer one appeared: a forged newer
  // incarnation must not lock the agent's own process out.)
  if (v.pub.has_incarnation) {
    v.require(m.incarnation == v.pub.incarnation, "one incarnation per process");
  } else {
    const std::uint32_t newest = v.ctx.newest_incarnation(m.agent_id);
    v.require(m.incarnation >= newest && m.incarnation - newest <= v.ctx.limits.incarnation_ahead,
              "a new process of an agent: no stale incarnation, none far ahead");
  }
}
void verify(const msg::Reading& m, const Verifier& v) {
  v.written_by_field_service();
  v.agent(m.agent_id);
  v.numbers(m.bearings, v.ctx.limits.max_bearings);
  v.number(m.position), v.number(m.value), v.time(m.taken_time_s), v.time(m.delivered_time_s), v.number(m.latency_ms);
  v.require(m.deliver_step >= m.step, "delivered no earlier than taken");
  v.step(m.step), v.step(m.deliver_step);
}
void verify(const msg::Measurement& m, const Verifier& v) {
  v.written_by_agent(m.agent_id, false);
  v.agent(m.agent_id);
  v.numbers(m.bearings, v.ctx.limits.max_bearings);
  v.number(m.position), v.number(m.value), v.number(m.noise_variance);
  v.step(m.step);
}
void verify(const msg::Clock& m, const Verifier& v) {
  v.written_by_field_service();
  v.text(m.reason);
  v.time(m.time_s), v.number(m.dt);
  v.require(m.dt >= 0, "a non-negative dt");
  if (v.ctx.agents > 0) v.require(m.live_agents <= v.ctx.agents, "live agents within the run");
  v.step(m.step);
  if (v.ctx.step_known && m.lockstep)
    v.require(m.step <= static_cast<unsigned __int128>(v.ctx.step) + v.ctx.limits.clock_jump, "no clock jump");
}
void verify(const msg::GroupMessage& m, const Verifier& v) {
  v.written_by_agent(m.sender, true);
  v.agent(m.sender);
  v.require(static_cast<std::int32_t>(m.kind) >= 0 && m.kind <= msg::GroupMsgKind::Merge, "kind inside its enum");
  v.text(m.reason);
  v.agents(m.recipients), v.agents(m.members);
  if (v.ctx.agents > 0) v.require(m.n_min <= v.ctx.agents, "n_min within the run");
  v.time(m.time_s);
  v.step(m.step);
}
void verify(const msg::GroupState& m, const Verifier& v) {
  v.require(v.pub.writer.role == Role::agent || v.pub.writer.role == Role::coordinator, "written by an agent");
  v.agent(v.pub.writer.agent);
  v.text(m.change), v.text(m.reason);
  v.agents(m.members), v.agent(m.estimator_id);
  v.step(m.step), v.step(m.formed_step);
}
void verify(const msg::GroupEstimate& m, const Verifier& v) {
  v.written_by_agent(m.estimator_id, false);
  v.agent(m.estimator_id);
  const std::size_t k = v.ctx.limits.max_state;
  v.numbers(m.state, k), v.numbers(m.covariance, k * k), v.numbers(m.hessian, 9);
  std::size_t dim = 0;
  while (dim * dim < m.covariance.size()) ++dim;
  v.require(dim * dim == m.covariance.size() && dim <= m.state.size(), "covariance k x k with k <= dim(state)");
  v.number(m.center), v.number(m.value), v.number(m.gradient), v.number(m.snr);
  v.require(m.targets.size() <= (v.ctx.agents == 0 ? 100000u : v.ctx.agents), "targets within the run's size");
  for (const auto& t : m.targets) v.agent(t.agent_id), v.number(t.position);
  v.text(m.filter);
  v.step(m.step);
}
void verify(const msg::SwitchRequest& m, const Verifier& v) {
  v.written_by_agent(m.agent_id, false);
  v.agent(m.agent_id);
  v.mode(m.from), v.mode(m.to);
  v.text(m.reason);
  v.number(m.position);
  v.step(m.step);
}
void verify(const msg::Event& m, const Verifier& v) {
  v.require(v.pub.writer.role != Role::outsider, "written by a swarm process");
  if (v.pub.writer.role == Role::agent || v.pub.writer.role == Role::coordinator) {
    v.require(m.source_id == wire::agent_source(v.pub.writer.agent), "an agent's event under its own source id");
    v.agent(v.pub.writer.agent);
  }
  if (v.pub.writer.role == Role::field_service)
    v.require(m.source_id == wire::kFieldServiceSource, "the field service's source id");
  v.text(m.component), v.text(m.kind);
  v.require(m.detail.size() <= v.ctx.limits.max_detail, "detail within its bound");
  v.require(m.severity >= 0 && m.severity <= 2, "severity 0..2");
  v.time(m.time_s);
  v.step(m.step);
}
void verify(const msg::TargetState& m, const Verifier& v) {
  v.written_by_field_service();
  v.require(m.target_id < v.ctx.limits.max_targets, "target id inside the run");
  v.number(m.position), v.number(m.velocity);
  v.step(m.step);
}
void verify(const msg::PublisherReport& m, const Verifier& v) {
  v.require(v.pub.writer.role != Role::outsider, "written by a swarm process");
  v.text(m.process);
  v.require(m.counts.size() <= v.ctx.limits.max_topics, "counts within their bound");
  for (const auto& c : m.counts) v.text(c.topic);
}

struct Slot {
  bool used = false;
  wire::Publication pub;
};

template <typename M>
void one(const char* topic, const std::vector<std::uint8_t>& cdr, Slot& slot, wire::Context& ctx,
         wire::Rejections& rejections, bool presence = false) {
  const std::optional<M> m = fuzz::from_cdr<M>(cdr.data(), cdr.size());
  if (!m) return;  // Cyclone would have dropped it
  const auto check = [&](const M& x) {
    if constexpr (std::is_same_v<M, msg::Pose>)
      return presence ? wire::check_presence(x, slot.pub, ctx) : wire::check(x, slot.pub, ctx);
    else
      return wire::check(x, slot.pub, ctx);
  };
  const Reason r = check(*m);
  if (check(*m) != r) broken(topic, "the check is a function of its inputs");
  if (r != Reason::accepted) {
    const std::string who = wire::identity_of(slot.pub.writer);
    (void)rejections.add(topic, who, r);
    return;
  }
  const Verifier v{topic, ctx, slot.pub};
  if constexpr (std::is_same_v<M, msg::Pose>)
    verify(*m, v, presence);
  else
    verify(*m, v);
  // What was accepted survives a round trip through the wire unchanged and is accepted again.
  const std::vector<std::uint8_t> bytes = fuzz::to_cdr(*m);
  const std::optional<M> again = fuzz::from_cdr<M>(bytes.data(), bytes.size());
  if (!again || fuzz::to_cdr(*again) != bytes) broken(topic, "an accepted sample encodes and decodes to itself");
  if (check(*again) != Reason::accepted) broken(topic, "a decoded copy of an accepted sample is accepted");
  wire::note(*m, slot.pub, ctx);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::InputReader in(data, size);
  const fuzz::RunHeader run = fuzz::read_run(in);
  wire::Context ctx(run.agents, run.max_steps);
  // The process's own clock (the field service's, or one it accepted) is a step of the run.
  constexpr msg::Step kMaxSteps = 10'000'000;  // scenario::kMaxSteps
  if (run.clock_known) ctx.advance(run.clock_step % ((run.max_steps ? run.max_steps : kMaxSteps) + 1), run.lockstep);
  Slot slots[fuzz::kSlots];
  wire::Rejections rejections;
  std::uint64_t rejected_before = 0;
  for (int n = 0; n < fuzz::kMaxRecords && !in.empty(); ++n) {
    const fuzz::Record rec = fuzz::read_record(in);
    Slot& slot = slots[rec.slot];
    if (!slot.used) {
      slot.used = true;
      slot.pub.writer = wire::parse_identity(rec.identity);
      // The identity grammar: what a swarm process announces parses back to the same writer.
      if (slot.pub.writer.role != Role::outsider &&
          wire::parse_identity(wire::identity_of(slot.pub.writer)) != slot.pub.writer)
        broken("identity", "identity_of and parse_identity disagree");
    }
    switch (rec.topic) {
      case fuzz::Topic::pose: one<msg::Pose>("swarm/pose", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::presence: one<msg::Pose>("swarm/presence", rec.cdr, slot, ctx, rejections, true); break;
      case fuzz::Topic::reading: one<msg::Reading>("swarm/reading", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::measurement: one<msg::Measurement>("swarm/measurement", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::clock: one<msg::Clock>("swarm/clock", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::group_msg: one<msg::GroupMessage>("swarm/group/msg", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::group_state: one<msg::GroupState>("swarm/group/state", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::group_estimate:
        one<msg::GroupEstimate>("swarm/group/estimate", rec.cdr, slot, ctx, rejections);
        break;
      case fuzz::Topic::switch_request: one<msg::SwitchRequest>("swarm/switch", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::event: one<msg::Event>("swarm/event", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::target: one<msg::TargetState>("swarm/target", rec.cdr, slot, ctx, rejections); break;
      case fuzz::Topic::report: one<msg::PublisherReport>("swarm/report", rec.cdr, slot, ctx, rejections); break;
    }
    if (rejections.total() < rejected_before) broken("rejections", "the count of rejections never goes down");
    rejected_before = rejections.total();
    // The newest step is inside its own window, and the newest incarnation of an agent is one a
    // new process of it may carry (the window arithmetic does not wrap).
    if (ctx.step_known && !ctx.step_ok(ctx.step)) broken("context", "the current step is outside its own window");
  }
  return 0;
}
