#pragma once
// The transport's fault layer (docs/FAULTS.md): every Writer::write and Reader::take consults
// the process's fault rules (swarm_faults' ProcessFaults, installed by runtime from --faults).
// Without rules the cost is one relaxed atomic load per sample. With rules: a write may be
// dropped (a reading is still sent, as a `dropped` marker, so that a lock-step agent is not left
// waiting) or held for delay_ms on a timer thread; a take hides samples from agents on the other
// side of a partition.
#include <functional>
#include <memory>
#include <optional>

#include "swarm/faults/transport.hpp"

namespace swarm::dds {

// Installs (or, with nullptr, removes) this process's fault rules. Thread-safe.
void set_process_faults(std::shared_ptr<const faults::ProcessFaults> pf);
std::shared_ptr<const faults::ProcessFaults> process_faults();

namespace detail {
bool faults_active();  // rules installed (relaxed atomic)
faults::Decision decide_write(const char* topic, std::optional<msg::AgentId> sender, std::optional<msg::Step> step,
                              std::uint64_t seq);
bool ignore_read(const char* topic, std::optional<msg::AgentId> sender, std::optional<msg::Step> step);
// Runs `write` after delay_ms on the fault layer's timer thread.
void defer(double delay_ms, std::function<void()> write);

// What the fault layer can tell about a sample, from the fields a message type has.
template <typename M>
std::optional<msg::AgentId> sender_of(const M& m) {
  if constexpr (requires { m.agent_id; })
    return static_cast<msg::AgentId>(m.agent_id);
  else if constexpr (requires { m.sender; })
    return static_cast<msg::AgentId>(m.sender);
  else if constexpr (requires { m.estimator_id; })
    return static_cast<msg::AgentId>(m.estimator_id);
  else
    return std::nullopt;
}
template <typename M>
std::optional<msg::Step> step_of(const M& m) {
  if constexpr (requires { m.step; })
    return static_cast<msg::Step>(m.step);
  else
    return std::nullopt;
}
template <typename M>
std::uint64_t seq_of(const M& m) {
  if constexpr (requires { m.seq; })
    return static_cast<std::uint64_t>(m.seq);
  else
    return 0;
}
// A type with a `dropped` flag is sent as a marker instead of being suppressed.
template <typename M>
constexpr bool has_drop_marker = requires(M m) {
  m.dropped = true;
};
}  // namespace detail

}  // namespace swarm::dds
