#pragma once
// The validated wire: one ingress check per topic, applied by swarm_dds's readers to every sample
// before any logic, world, launcher or recorder sees it (docs/SECURITY.md, "Plain mode: the
// validated wire"). Pure: no DDS, no logging, no clock reads. A check returns a typed Reason;
// the caller drops a rejected sample, counts it and reports it.
//
// Inputs of a check:
// - the sample (the C++ message of messages.hpp);
// - who wrote it (Writer), parsed once per publication from the identity its process announced
//   in the USER_DATA of its writers ("agent-3", "field_service", ...; dds::writer_identity);
//   an empty or unknown identity is an outsider, whose samples are never accepted;
// - what this reader already knows of that publication (Publication: e.g. the incarnation and
//   sequence numbers it wrote so far), updated by note() when a sample is accepted;
// - the run (Context: the agent count, the current step, each agent's highest incarnation).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/messages.hpp"

namespace swarm::wire {

// Why a sample was rejected. `accepted` is not a rejection.
enum class Reason : std::uint8_t {
  accepted = 0,
  outsider,                     // the writer announced no swarm identity
  wrong_writer,                 // the writer may not write this topic, or not with this id
  non_finite,                   // a NaN or infinite number, or a coordinate beyond Limits::max_abs
  agent_out_of_range,           // an agent id (or target id) outside the run
  step_out_of_window,           // a step too far ahead of the current step (or the clock jumped)
  stale_or_future_incarnation,  // an incarnation below the agent's newest, far beyond it, or changing within one
                                // process
  sequence,                     // a sequence number that jumps too far, or whose incarnation part is not the writer's
  oversized,                    // a string or sequence above its bound
  bad_enum,                     // an enum value outside its type
  inconsistent_sizes,           // sizes that do not fit together (covariance != dim(state)^2, ...)
  not_member,                   // an estimator that is not among its group's members
  bad_text,                     // a string that is not valid UTF-8 (it would end up in JSON and logs)
};
inline constexpr std::size_t kReasonCount = 13;
const char* to_string(Reason r);

// The kinds of swarm process a writer can speak for (the identity grammar).
enum class Role : std::uint8_t {
  outsider = 0,   // empty or unknown identity
  agent,          // "agent-N"
  coordinator,    // "coordinator-N": the group service of agent N in a process of its own
  field_service,  // "field_service"
  recorder,       // "recorder"
  launcher,       // "launcher": swarm run's observer and fault injector
  tool,           // "tool" or "tool-NAME": swarm's own probes and tests (bench, check)
};
const char* to_string(Role r);

struct Writer {
  Role role = Role::outsider;
  msg::AgentId agent = 0;  // agent and coordinator: N
  bool operator==(const Writer&) const = default;
};
// "agent-3" -> {agent, 3}; "field_service" -> {field_service}; anything else -> {outsider}.
// N must be decimal, without sign or leading zeros, and below 2^32.
Writer parse_identity(std::string_view identity);
// The identity a process announces for `w` (the inverse of parse_identity; outsider: "").
std::string identity_of(const Writer& w);

// The Event.source_id of each writer (0 the field service, N + 1 agent N, kLauncherSource, ...;
// a tool: kToolSource or any id above the run's agents that is no process's).
inline constexpr std::uint32_t kFieldServiceSource = 0;
inline constexpr std::uint32_t kLauncherSource = 0xFFFFFFF0u;
inline constexpr std::uint32_t kRecorderSource = 0xFFFFFFF1u;
inline constexpr std::uint32_t kToolSource = 0xFFFFFFF2u;
inline std::uint32_t agent_source(msg::AgentId a) { return a + 1; }

// Bounds. The IDL bounds sequences (MAX_TARGETS, MAX_FILTER_STATE, ...) and Cyclone enforces
// them on receipt; strings are unbounded in the IDL and bounded here.
struct Limits {
  std::size_t max_text = 256;            // reason, change, component, kind, filter, process, topic names
  std::size_t max_detail = 64 * 1024;    // Event.detail (a JSON object)
  std::size_t max_bearings = 16;         // idl MAX_TARGETS
  std::size_t max_state = 16;            // idl MAX_FILTER_STATE
  std::size_t max_topics = 32;           // idl MAX_TOPICS
  std::uint32_t max_targets = 16;        // TargetState.target_id < max_targets
  double max_abs = 1e9;                  // |coordinate|, |value|, ... (finite and not absurd)
  msg::Step step_ahead = 1000;           // a sample's step at most this far beyond the current step
  msg::Step clock_jump = 16;             // a clock moves forward at most this much at once
  msg::Step latency_steps = 1000;        // Reading.deliver_step - step
  std::uint32_t incarnation_ahead = 64;  // a new process's incarnation at most this far beyond the newest
  std::uint64_t seq_jump =
      1u << 24;  // GroupMessage/Event seq counters: the first at most this, then at most this much further per sample
};

// What the run is and where it is, as this process knows it.
struct Context {
  std::uint32_t agents = 0;                // the run's agent count; 0: unknown (every agent id accepted)
  msg::Step max_steps = 0;                 // the run's step limit; 0: unknown (no absolute bound)
  bool step_known = false;                 // a clock was written or accepted
  msg::Step step = 0;                      // the newest clock step written or accepted by this process
  bool lockstep = true;                    // that clock's mode: in wall-clock runs agents step on their own
                                           // clocks, so only the absolute bound (max_steps) applies
  std::vector<std::uint32_t> incarnation;  // per agent id: the newest incarnation accepted (size agents)
  Limits limits;

  explicit Context(std::uint32_t agents_ = 0, msg::Step max_steps_ = 0);
  // A sample's step is not too far ahead: at most the current step + step_ahead (lock-step
  // clock known) and at most max_steps + step_ahead (max_steps known).
  bool step_ok(msg::Step s) const;
  std::uint32_t newest_incarnation(msg::AgentId a) const { return a < incarnation.size() ? incarnation[a] : 0; }
  // A clock was written by this process or accepted: steps are checked against it.
  void advance(msg::Step s, bool lockstep_clock);
};

// What a reader knows about one publication (one DDS writer of one process) so far.
struct Publication {
  Writer writer;
  bool has_incarnation = false;
  std::uint32_t incarnation = 0;  // the incarnation its samples carry (one per process)
  bool has_seq = false;
  std::uint64_t seq = 0;  // the newest GroupMessage/Event seq accepted from it
};

// ---- the checks: pure, read-only ------------------------------------------------------------
Reason check(const msg::Pose& m, const Publication& pub, const Context& ctx);
Reason check_presence(const msg::Pose& m, const Publication& pub, const Context& ctx);  // swarm/presence
Reason check(const msg::Reading& m, const Publication& pub, const Context& ctx);
Reason check(const msg::Measurement& m, const Publication& pub, const Context& ctx);
Reason check(const msg::Clock& m, const Publication& pub, const Context& ctx);
Reason check(const msg::GroupMessage& m, const Publication& pub, const Context& ctx);
Reason check(const msg::GroupState& m, const Publication& pub, const Context& ctx);
Reason check(const msg::GroupEstimate& m, const Publication& pub, const Context& ctx);
Reason check(const msg::SwitchRequest& m, const Publication& pub, const Context& ctx);
Reason check(const msg::Event& m, const Publication& pub, const Context& ctx);
Reason check(const msg::TargetState& m, const Publication& pub, const Context& ctx);
Reason check(const msg::PublisherReport& m, const Publication& pub, const Context& ctx);

// ---- after an accepted sample: what it teaches the reader -----------------------------------
void note(const msg::Pose& m, Publication& pub, Context& ctx);
void note(const msg::Clock& m, Publication& pub, Context& ctx);
void note(const msg::GroupMessage& m, Publication& pub, Context& ctx);
void note(const msg::Event& m, Publication& pub, Context& ctx);
template <typename M>
void note(const M&, Publication&, Context&) {}  // topics without sequence or incarnation state

// check, then note if accepted.
template <typename M>
Reason admit(const M& m, Publication& pub, Context& ctx) {
  const Reason r = check(m, pub, ctx);
  if (r == Reason::accepted) note(m, pub, ctx);
  return r;
}
inline Reason admit_presence(const msg::Pose& m, Publication& pub, Context& ctx) {
  const Reason r = check_presence(m, pub, ctx);
  if (r == Reason::accepted) note(m, pub, ctx);
  return r;
}

// ---- counting rejections --------------------------------------------------------------------
// Rejections of one process, by topic, writer identity and reason. Not thread-safe (the dds layer
// locks). The first rejection of each (writer, reason) is `fresh` (to be logged and reported
// once; later ones are only counted).
struct RejectionCount {
  std::string topic;
  std::string writer;  // the identity as announced ("" for none)
  Reason reason = Reason::accepted;
  std::uint64_t count = 0;
};
inline constexpr std::size_t kMaxRejectionRows = 256;  // then further writers count as kOtherWriters
inline constexpr const char* kOtherWriters = "(other writers)";
class Rejections {
 public:
  // Counts one rejection; true if it is the first of (writer, reason) in this process.
  bool add(std::string_view topic, std::string_view writer, Reason reason);
  const std::vector<RejectionCount>& counts() const { return counts_; }
  std::uint64_t total() const;

 private:
  std::vector<RejectionCount> counts_;
};

}  // namespace swarm::wire
