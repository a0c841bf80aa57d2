// The agent's start-up gates: before its first pose, its peers' writers (and our measurement
// writer matched by their readers); around it, the outside observers a run expects.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "agent_endpoints.hpp"
#include "swarm/agent/agent_shell.hpp"
#include "swarm/dds/discovery.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::agent {
namespace {
using Clock = std::chrono::steady_clock;
constexpr double kPeerWaitS = 10.0;
// The recorder is up before any agent starts (the launcher waits for its recorder.ready): this
// bound only matters when it has died, and then the recording is lost anyway.
constexpr double kRecorderWaitS = 30.0;
constexpr double kInStepWaitS = 5.0;
}  // namespace

AgentShell::GateWait AgentShell::wait_gate(Clock::time_point deadline, const std::function<bool()>& done,
                                           const std::function<bool()>& give_up) {
  while (true) {
    if (runtime::stop_requested() || halted()) return GateWait::interrupted;
    if (done()) return GateWait::done;
    if (Clock::now() >= deadline || (give_up && give_up())) return GateWait::gave_up;
    dds_->gates->wait(std::chrono::milliseconds(10));
    take_inputs();
    dds_->groups.poll(runtime::wall_seconds(), 0);
  }
}

// Before the first pose (which the world waits for): with a strategy that uses peers, wait until
// our readers have matched every agent's writers (ours included) of the topics the strategy
// waits on: group messages (a request for help at step 0 must reach every candidate), poses and
// measurements (a team strategy steps on every live agent's measurement; a peer it has not seen
// yet once the world runs at hundreds of steps a second could be left out of a step by this agent
// and not by the others). A restarted agent joins a running world and does not wait; after
// kPeerWaitS it goes on regardless. False if interrupted.
bool AgentShell::wait_for_peers() {
  const bool forms_groups = driver_->logic().uses_peers() || o_.scripted.has_value();
  if (!forms_groups || o_.incarnation > 0) return true;
  const auto need = static_cast<std::uint32_t>(sc_.agents.count);
  const auto measurement_writers = [&] { return dds_->coop ? dds_->coop->measurements.matched_writers() : need; };
  // ... and our measurement writer has matched every other agent's reader: discovery is not
  // symmetric, and a measurement (volatile) written before our writer knows a peer's reader never
  // reaches that peer, which would then wait for it until it forces its step without it.
  std::uint32_t external_peers = 0;
  for (const int id : sc_.agents.external) external_peers += static_cast<msg::AgentId>(id) != o_.id;
  const std::uint32_t readers_needed = need - 1 - std::min(need - 1, external_peers);
  const std::string self = "agent-" + std::to_string(o_.id);
  const auto measurement_readers = [&]() -> std::uint32_t {
    if (!dds_->coop) return readers_needed;
    std::uint32_t k = 0;
    for (const auto& who : dds::matched_reader_identities(dds_->measurement_writer.get()))
      k += who.rfind("agent-", 0) == 0 && who != self;
    return k;
  };
  const auto matched = [&] {
    const std::uint32_t m =
        std::min({dds_->groups.matched_writers(), dds_->peer_poses.matched_writers(), measurement_writers()});
    return m >= need && measurement_readers() >= readers_needed ? need : std::min(m, need - 1);
  };
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kPeerWaitS));
  const GateWait w = wait_gate(deadline, [&] { return matched() >= need; });
  if (w == GateWait::interrupted) return false;
  if (w == GateWait::gave_up) {
    log_->warn(
        "after {:.0f} s, matched {} of {} agents' group, {} pose and {} measurement writers, and {} of {} other agents' "
        "measurement readers; starting anyway",
        kPeerWaitS, dds_->groups.matched_writers(), need, dds_->peer_poses.matched_writers(), measurement_writers(),
        measurement_readers(), readers_needed);
    return true;
  }
  log_->debug(
      "matched every agent's group, pose and measurement writers, and every other agent's measurement reader, after {:.3f} s",
      now_s());
  return true;
}

// Before the first pose, in a recorded run (RUN_DIR/recorder.ready, which the launcher waits for
// before it starts any agent): wait until our writers of the volatile topics, measurements and
// group messages, have matched the recorder's readers. Discovery is not symmetric: the recorder's
// reader can have matched our writer (recorder.seen.json, which the world's first step waits for)
// while our writer has not learnt of that reader yet, and a volatile sample written before then
// never reaches the recorder. CI lost all 17 of one agent's group messages that way: a group
// formed at step 10 of a fast lock-step run, more than a second after the world's recorder gate
// had passed, and the other agents got every one of them. (Matched is not yet in step: the next
// gate, wait_for_readers_in_step.) After kRecorderWaitS it goes on with a warning (the loss check
// will name what is missing). False if interrupted.
bool AgentShell::wait_for_recorder() {
  std::error_code ec;
  if (!std::filesystem::exists(o_.run_dir + "/recorder.ready", ec)) return true;
  const std::pair<const char*, dds_entity_t> writers[] = {
      {dds::Topic<msg::Measurement>::name, dds_->measurement_writer.get()},
      {dds::Topic<msg::GroupMessage>::name, dds_->groups.message_writer()}};
  std::string unmatched;
  const auto matched = [&] {
    unmatched.clear();
    for (const auto& [topic, w] : writers)
      if (!dds::matched_reader_identities(w).count("recorder"))
        unmatched += (unmatched.empty() ? "" : ", ") + std::string(topic);
    return unmatched.empty();
  };
  const double started_s = now_s();
  if (!matched()) log_->debug("a recorded run: waiting until the recorder's readers of {} are matched", unmatched);
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kRecorderWaitS));
  const GateWait w = wait_gate(deadline, matched);
  if (w == GateWait::interrupted) return false;
  if (w == GateWait::gave_up) {
    log_->warn(
        "after {:.0f} s, our writers of {} have not matched the recorder; starting anyway (the recording may "
        "miss their first samples)",
        kRecorderWaitS, unmatched);
    return true;
  }
  log_->debug("the recorder's readers matched our volatile writers after {:.3f} s", now_s() - started_s);
  return true;
}

// Before the first pose, after the gates above: our volatile writers (measurements, group
// messages) in step with every reader they have matched, the recorder's and the peers'. A Cyclone
// reader drops a writer's data until it has had a heartbeat from it, and takes the range of the
// first heartbeat it gets as written before its time; its request for one (a pre-emptive
// acknack, 10 ms after it matched the writer) is ignored if it arrives before the writer has
// matched the reader, and is repeated a second later; and a writer that has written nothing sends
// no heartbeat of its own. Matched on both sides (the world's recorder gate, wait_for_recorder)
// is therefore not enough: CI's recording once lacked all 41 of one agent's group messages while
// both peers got every one, and one sample of a writer was often lost at start-up. So each writer
// disposes its own instance (our key and no data: every reader skips it, nothing records or counts
// it) and we wait until every reader it has matched has acknowledged that, which a reader can only
// do once it has our heartbeat. After kInStepWaitS (a reader that never acknowledges: a hostile
// peer) it goes on with a warning. False if interrupted.
bool AgentShell::wait_for_readers_in_step() {
  msg::Measurement own{};
  own.agent_id = o_.id;
  dds_->measurement_writer.dispose(own);
  // A Fast DDS 2.9 reader of swarm/group/msg delivered no group message at all once it had been
  // sent this dispose (the interop test's reader got none of 121; its measurements were whole), so
  // with a reader that announced no swarm identity matched, the group writer is left unprimed, as
  // before this gate (that reader, and those matched after it, may miss the first messages).
  if (!dds::matched_reader_identities(dds_->groups.message_writer()).count("")) dds_->groups.prime_message_writer();
  const std::pair<const char*, dds_entity_t> writers[] = {
      {dds::Topic<msg::Measurement>::name, dds_->measurement_writer.get()},
      {dds::Topic<msg::GroupMessage>::name, dds_->groups.message_writer()}};
  std::string unacked;
  const auto acked = [&] {
    unacked.clear();
    for (const auto& [topic, w] : writers)
      if (dds_wait_for_acks(w, 0) != DDS_RETCODE_OK) unacked += (unacked.empty() ? "" : ", ") + std::string(topic);
    return unacked.empty();
  };
  const double started_s = now_s();
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kInStepWaitS));
  const GateWait w = wait_gate(deadline, acked);
  if (w == GateWait::interrupted) return false;
  if (w == GateWait::gave_up) {
    log_->warn(
        "after {:.0f} s, not every reader matched by our writers of {} has acknowledged them; starting anyway (such a "
        "reader may miss their first samples)",
        kInStepWaitS, unacked);
    return true;
  }
  log_->info("our measurement and group-message writers are in step with their {} and {} readers after {:.3f} s",
             dds_->measurement_writer.matched_readers(), dds_->groups.message_readers(), now_s() - started_s);
  return true;
}

// The step-0 pose (the driver's start), and around it, when the run expects outside observers
// (scenario observers, swarm run --observers N; docs/INTEROP.md, "Joining from the start"):
// discovery between this process and an observer runs on its own, in both directions, so the
// world's own matches say nothing of ours. Before the pose: wait until N outside participants
// (none of the run's identities) are matched by every one of our writers of a topic they read
// (pose, measurement, events, estimates, switches: dds::observers_status). After it: wait until
// every reader of our pose has acknowledged it, which an observer does only once it has matched
// our writer from its side too. Then say so with an agent_observed event, which the world's first
// step waits for.
//
// The order is what makes the acknowledgement mean something: Cyclone takes a reader it matches
// as having acknowledged everything written before (the match starts at the writer's latest
// sequence number; the history goes out when the reader asks for it), so waiting for the acks
// of a pose written before the observer's reader was matched returns at once. The agent then
// said it was observed before the observer had matched its writers, the world started, and by
// the time the observer matched the pose writer, some 10 steps later, KEEP_LAST(8) had let the
// first poses go (a Fast DDS observer missed an agent's poses of steps 0-3; docs/ARCHITECTURE.md,
// "The critical path"). A restarted agent joins a running world and does not wait; after
// observers.timeout_s, or once the world has started without us, the event says what was
// missing. False if interrupted (the pose may not have been written).
bool AgentShell::start_observed() {
  if (sc_.observers.count <= 0 || o_.incarnation > 0) {
    driver_->start(0.0);
    return true;
  }
  const auto want = static_cast<std::size_t>(sc_.observers.count);
  const std::string whose = "agent " + std::to_string(o_.id);
  std::vector<dds::ObservedWriter> ours = {{dds::Topic<msg::Pose>::name, "", dds_->pose_writer.get()},
                                           {dds::Topic<msg::Measurement>::name, "", dds_->measurement_writer.get()},
                                           {dds::Topic<msg::Event>::name, "", dds_->events.get()}};
  if (dds_->coop) {
    ours.push_back({dds::Topic<msg::GroupEstimate>::name, "", dds_->coop->estimate_writer.get()});
    ours.push_back({dds::Topic<msg::SwitchRequest>::name, "", dds_->coop->switch_writer.get()});
  }
  dds::DomainDiscovery d(dds_->participant.get());
  const double started_s = now_s();
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(sc_.observers.timeout_s));
  dds::ObserversStatus st;
  // Until `done`; false once interrupted, and `gave_up` at the deadline or once the world has
  // started without us.
  bool gave_up = false;
  const auto wait_until = [&](const std::function<bool()>& done) {
    const GateWait w = wait_gate(deadline, done, [&] { return driver_->clock_step() > 0; });
    gave_up = gave_up || w == GateWait::gave_up;
    return w != GateWait::interrupted;
  };
  if (!wait_until([&] {
        d.update();
        st = dds::observers_status(d, ours, whose);
        return st.ready.size() >= want;
      }))
    return false;
  driver_->start(0.0);
  // (After giving up on the matches, an acknowledgement proves nothing: the pose goes on.)
  bool acked = false;
  if (!gave_up && !wait_until([&] {
        acked = dds_wait_for_acks(dds_->pose_writer.get(), 0) == DDS_RETCODE_OK;
        return acked;
      }))
    return false;
  observers_wait_s_ = now_s() - started_s;
  std::string missing;
  if (gave_up) {
    missing = fmt::format("{} of {} outside observer(s) matched by its writers after {:.1f} s", st.ready.size(), want,
                          observers_wait_s_);
    for (const auto& [p, lack] : st.not_ready) missing += "; participant " + p + ": " + lack;
    if (st.ready.size() >= want && !acked) missing += "; a reader of swarm/pose has not acknowledged its step-0 pose";
    if (driver_->clock_step() > 0) missing += " (the world started without waiting longer)";
    log_->warn("{}: {}; going on (an observer may miss this agent's first samples)", whose, missing);
  } else {
    log_->info("{} outside observer(s) matched by this agent's writers after {:.3f} s (waited {:.3f} s)",
               st.ready.size(), now_s(), observers_wait_s_);
  }
  event("agent_observed", nlohmann::json{{"agent", o_.id},
                                         {"matched", !gave_up},
                                         {"observers", st.ready.size()},
                                         {"waited_s", observers_wait_s_},
                                         {"missing", missing}}
                              .dump());
  return true;
}

}  // namespace swarm::agent
