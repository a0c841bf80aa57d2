// The gates the world's first step waits on, while poses are answered: the recorder (a recorded
// run), external agents' measurement writers, and outside observers; each gives up after its
// timeout with a warning naming what is missing.
#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "field_shell_impl.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::field {
namespace {
using msg::AgentId;
}  // namespace

FieldShell::Impl::RecorderSeen FieldShell::Impl::recorder_seen() const {
  RecorderSeen r;
  std::ifstream f(o.run_dir + "/recorder.seen.json");
  const nlohmann::json j = f ? nlohmann::json::parse(f, nullptr, false) : nlohmann::json();
  if (!j.is_object()) return r;
  const auto names = [&](const char* key, std::set<std::string>& out) {
    if (j.contains(key) && j[key].is_array())
      for (const auto& p : j[key])
        if (p.is_string()) out.insert(p.get<std::string>());
  };
  names("poses_from", r.posed);
  names("measurement_writers_from", r.measured);
  names("group_writers_from", r.grouped);
  std::set<std::string> clocked;
  names("clock_from", clocked);
  r.clock = clocked.count("field_service") > 0;
  if (j.contains("readings_for") && j["readings_for"].is_array())
    for (const auto& a : j["readings_for"])
      if (a.is_number_unsigned()) r.read.insert(a.get<AgentId>());
  return r;
}

bool FieldShell::Impl::recorder_has_clock() {
  if (o.recorder_wait_s <= 0.0) return true;
  if (!recorder_clock_seen) recorder_clock_seen = recorder_seen().clock;
  return recorder_clock_seen;
}

void FieldShell::Impl::wait_for_recorder() {
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.recorder_wait_s));
  std::vector<AgentId> unseen;
  while (!runtime::stop_requested()) {
    const RecorderSeen r = recorder_seen();
    recorder_clock_seen = recorder_clock_seen || r.clock;
    for (const std::string& who : r.measured)
      if (const auto id = agent_of(who); id && held_for_recorder.count(*id)) {
        release_held_readings(*id);
        log->info("the recorder has matched external agent {}'s measurement writer after {:.3f} s: its readings go out",
                  *id, now_s());
      }
    unseen.clear();
    for (const AgentId id : driver.live_agents()) {
      const bool reading_out = driver.answered(id) > 0;  // (a wall-clock drop sends none)
      const std::string who = "agent-" + std::to_string(id);
      // (An external agent may have no group-message writer: it is not waited for.)
      const bool grouped_or_external = r.grouped.count(who) > 0 || sc.agents.is_external(static_cast<int>(id));
      if (!r.posed.count(who) || !r.measured.count(who) || !grouped_or_external || (reading_out && !r.read.count(id)))
        unseen.push_back(id);
    }
    if (unseen.empty() && recorder_clock_seen) {
      log->info("the recorder has every agent after {:.3f} s", now_s());
      return;
    }
    if (Clock::now() >= deadline) break;
    pump(kPumpWait);
  }
  if (runtime::stop_requested()) return;
  std::string who;
  for (const AgentId id : unseen) who += (who.empty() ? "" : ", ") + std::to_string(id);
  if (!unseen.empty())
    log->warn(
        "the recorder has not stored a pose of agent(s) {}, or our reading for it, or matched its measurement "
        "or group-message writer, after {:.1f} s; the world "
        "starts without waiting longer (their first samples may be missing from the recording)",
        who, o.recorder_wait_s);
  if (!recorder_clock_seen)
    log->warn(
        "the recorder has not stored a clock sample of the world after {:.1f} s; the world starts without "
        "waiting longer (its first steps may be missing from the recording)",
        o.recorder_wait_s);
}

void FieldShell::Impl::release_held_readings(std::optional<AgentId> id) {
  if (id)
    held_for_recorder.erase(*id);
  else
    held_for_recorder.clear();
  std::vector<msg::Reading> out;
  out.swap(held_readings);
  for (const msg::Reading& r : out) publish_reading(r);  // (those still held go back)
}

std::optional<AgentId> FieldShell::Impl::agent_of(const std::string& who) {
  static const std::string prefix = "agent-";
  if (who.rfind(prefix, 0) != 0 || who.size() == prefix.size()) return std::nullopt;
  AgentId id = 0;
  for (std::size_t i = prefix.size(); i < who.size(); ++i) {
    if (who[i] < '0' || who[i] > '9' || id > 100000000u) return std::nullopt;
    id = id * 10 + static_cast<AgentId>(who[i] - '0');
  }
  return id;
}

void FieldShell::Impl::wait_for_external_agents() {
  dds::DomainDiscovery d(participant.get());
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.start_timeout_s));
  std::vector<int> missing;
  while (!runtime::stop_requested()) {
    d.update();
    missing.clear();
    for (const int id : sc.agents.external) {
      const std::string who = "agent-" + std::to_string(id);
      const bool found = std::any_of(d.writers().begin(), d.writers().end(), [&](const auto& w) {
        return w.second.identity == who && w.second.topic == dds::Topic<msg::Measurement>::name;
      });
      if (!found) missing.push_back(id);
    }
    if (missing.empty()) {
      log->info("every external agent's measurement writer is there after {:.3f} s", now_s());
      return;
    }
    if (Clock::now() >= deadline) break;
    pump(kPumpWait);
  }
  if (runtime::stop_requested()) return;
  std::string who;
  for (const int id : missing) who += (who.empty() ? "" : ", ") + std::to_string(id);
  log->warn(
      "no writer of {} announced as agent-N for external agent(s) {} after {:.1f} s; the world starts without "
      "waiting longer (the swarm's agents step without their measurements)",
      dds::Topic<msg::Measurement>::name, who, o.start_timeout_s);
}

void FieldShell::Impl::wait_for_observers() {
  const auto want = static_cast<std::size_t>(sc.observers.count);
  dds::DomainDiscovery d(participant.get());
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sc.observers.timeout_s));
  const double started_s = now_s();
  dds::ObserversStatus st;
  bool acked = false, clock_after_match = false;
  std::vector<AgentId> unreported;
  bool an_agent_gave_up = false;
  while (!runtime::stop_requested()) {
    d.update();
    st = dds::observers_status(d, observed_writers(), "the world");
    // Cyclone counts what a writer wrote before it matched a reader as acknowledged by that
    // reader, so only a clock written after the observers matched proves that they have matched
    // the world's writer from their side (the agents' gate, start_observed, does the same with
    // its step-0 pose): the current clock again, once they are matched.
    if (st.ready.size() >= want && !clock_after_match) {
      driver.heartbeat();
      clock_after_match = true;
    }
    acked = clock_after_match && dds_wait_for_acks(clock_writer.get(), 0) == DDS_RETCODE_OK;
    unreported = agents_unreported();
    if (st.ready.size() >= want && acked && unreported.empty()) {
      observers_waited_s = now_s() - started_s;
      log->info("{} outside observer(s) ready after {:.3f} s (waited {:.3f} s){}", st.ready.size(), now_s(),
                observers_waited_s, agents_observed_summary());
      warn_unmatched_agents();
      return;
    }
    // An agent that gave up on them waited observers.timeout_s before its step-0 pose, which
    // this gate comes after: the observers had their time.
    an_agent_gave_up = unreported.empty() && std::any_of(agents_observed.begin(), agents_observed.end(),
                                                         [](const auto& a) { return !a.second.matched; });
    if (Clock::now() >= deadline || an_agent_gave_up) break;
    pump(kPumpWait);
  }
  observers_waited_s = now_s() - started_s;
  if (runtime::stop_requested()) return;
  std::string what;
  for (const auto& [p, lack] : st.not_ready) what += "; participant " + p + ": " + lack;
  if (st.ready.size() >= want && !acked) what += "; a reader of swarm/clock has not acknowledged the world's clock";
  if (st.not_ready.empty() && st.ready.size() < want)
    what += "; no other outside participant is in the domain (is it in domain " +
            std::to_string(dds::default_domain()) + ", with the run's ports? docs/INTEROP.md)";
  for (const AgentId id : unreported)
    what += "; agent " + std::to_string(id) + " has not said whether the observers matched its writers";
  if (an_agent_gave_up) what += "; the agents gave up on them after observers.timeout_s before their first pose";
  warn_unmatched_agents();
  log->warn(
      "{} of {} outside observer(s) ready after {:.1f} s{}; the world starts without waiting longer (an observer "
      "may miss the first samples)",
      st.ready.size(), want, observers_waited_s, what);
}

std::vector<dds::ObservedWriter> FieldShell::Impl::observed_writers() const {
  std::vector<dds::ObservedWriter> ours = {{dds::Topic<msg::Clock>::name, "", clock_writer.get()},
                                           {dds::Topic<msg::Event>::name, "", events.get()}};
  if (targets) ours.push_back({dds::Topic<msg::TargetState>::name, "", targets->get()});
  for (const auto& [id, w] : reading_writers)
    ours.push_back({dds::Topic<msg::Reading>::name, dds::agent_partition(id), w->get()});
  return ours;
}

void FieldShell::Impl::wait_for_agents_met() {
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.start_timeout_s));
  const double started_s = now_s();
  std::vector<AgentId> unmet;
  while (!runtime::stop_requested()) {
    unmet.clear();
    for (const AgentId id : own_live_agents())
      if (!agents_met.count(id)) unmet.push_back(id);
    if (unmet.empty() || Clock::now() >= deadline) break;
    pump(kPumpWait);
  }
  met_waited_s = now_s() - started_s;
  if (runtime::stop_requested()) return;
  if (unmet.empty()) {
    log->info("every agent has seen every other after {:.3f} s (waited {:.3f} s)", now_s(), met_waited_s);
    return;
  }
  std::string who;
  for (const AgentId id : unmet) who += (who.empty() ? "" : ", ") + std::to_string(id);
  log->warn(
      "clock.start is met, but after {:.1f} s {} agent(s) have not seen every other ({}); the world starts "
      "without waiting longer",
      met_waited_s, unmet.size(), who);
}

std::vector<AgentId> FieldShell::Impl::own_live_agents() const {
  std::vector<AgentId> out;
  for (const AgentId id : driver.live_agents())
    if (!sc.agents.is_external(static_cast<int>(id))) out.push_back(id);
  return out;
}

std::vector<AgentId> FieldShell::Impl::agents_unreported() const {
  std::vector<AgentId> out;
  for (const AgentId id : own_live_agents())
    if (!agents_observed.count(id)) out.push_back(id);
  return out;
}

std::string FieldShell::Impl::agents_observed_summary() const {
  std::size_t n = 0;
  for (const auto& [id, r] : agents_observed) n += r.matched ? 1 : 0;
  return fmt::format(", the writers of {} agent(s) matched by them", n);
}

void FieldShell::Impl::warn_unmatched_agents() const {
  for (const auto& [id, r] : agents_observed)
    if (!r.matched)
      log->warn("agent {} started without every observer matched: {} (that observer may miss its first samples)", id,
                r.missing);
}

}  // namespace swarm::field
