// swarm-agent: one agent of the swarm, its own process. A thin shell that wires the pure
// AgentLogic (swarm_agent) to DDS: it publishes the agent's pose and measurements, receives its
// own readings from the field service, and acts once per step of the lock-step clock (or at a
// fixed rate in wall-clock mode). It also embeds the agent's group-formation service (a pure
// GroupMember wired to DDS by GroupShell, docs/GROUP_FORMATION.md "Over DDS") and publishes its
// group in Pose.group_id.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "swarm/agent/from_scenario.hpp"
#include "swarm/agent/membership.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/field/field.hpp"
#include "swarm/groups/group_shell.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace {
using namespace swarm;
using Clock = std::chrono::steady_clock;
using msg::Step;

class AgentShell {
 public:
  AgentShell(const scenario::Scenario& sc, msg::AgentId id, std::uint32_t incarnation,
             std::shared_ptr<spdlog::logger> log, std::string run_dir, double world_timeout_s,
             std::optional<groups::ScriptedRequest> scripted, std::optional<Vec3> start_at)
      : sc_(sc),
        logic_(config(sc, id, incarnation, start_at)),
        log_(std::move(log)),
        run_dir_(std::move(run_dir)),
        world_timeout_s_(world_timeout_s),
        pose_writer_(participant_),
        events_(participant_),
        report_(participant_),
        readings_(participant_, dds::agent_partition(id)),
        clock_(participant_),
        peer_poses_(participant_, logic_.uses_peers()),
        measurement_writer_(participant_),
        waitset_(participant_),
        groups_(participant_, id, agent::group_config(logic_.config(), sc_.clock.lockstep), log_,
                groups::GroupShell::Poses::FedByCaller,
                logic_.uses_peers() ? groups::GroupShell::Presence::None : groups::GroupShell::Presence::Publish),
        scripted_(scripted) {
    waitset_.attach(readings_);
    waitset_.attach(clock_);
    peer_poses_.attach(waitset_);
    if (logic_.uses_peers()) {
      coop_.emplace(participant_);
      waitset_.attach(coop_->measurements);
      waitset_.attach(coop_->estimates);
      waitset_.attach(coop_->switches);
    }
    groups_.attach(waitset_);
    groups_.on_event([this](const groups::GroupEvent& e) {
      if (e.kind == groups::GroupEvent::Kind::Refused) {
        ++refused_;
        refusal_ = e.reason;
      }
      event(std::string("group_") + groups::to_string(e.kind),
            nlohmann::json{{"agent", logic_.config().id}, {"group", e.group_id}, {"epoch", e.epoch},
                           {"members", e.members}, {"subjects", e.subjects}, {"n_min", e.n_min}, {"reason", e.reason}}
                .dump());
    });
    runtime::set_stop_callback([this](int) { participant_.interrupt(); });
  }

  int run() {
    const auto& cfg = logic_.config();
    log_->info("agent {} (incarnation {}) runs '{}' from ({:.3f}, {:.3f}, {:.3f})", cfg.id, cfg.incarnation,
               agent::to_string(cfg.strategy), cfg.start.x(), cfg.start.y(), cfg.start.z());
    if (!wait_for_peers()) {
      reason_ = "interrupted";
      finish();
      return runtime::kExitInterrupted;
    }
    publish_pose(logic_.initial_pose(0.0));
    last_world_heard_ = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc_.clock.rate_hz));
    // Wall clock: the agent's own timer, started by the world's first step.
    std::optional<Clock::time_point> next_tick;
    int rc = runtime::kExitOk;
    while (true) {
      if (runtime::stop_requested()) { rc = runtime::kExitInterrupted; reason_ = "interrupted"; break; }
      // At most 25 ms: the group protocol ticks at least every heartbeat_interval_s / 2. (Until
      // the world's first step there is no tick to wake for: a wait of zero there made every
      // agent of a wall-clock run spin through the whole start-up.)
      const Clock::duration cap = std::chrono::milliseconds(25);
      waitset_.wait(std::chrono::nanoseconds(
          next_tick ? std::clamp<Clock::duration>(*next_tick - Clock::now(), Clock::duration::zero(), cap) : cap));
      take_inputs();
      // Stamped with the world's step (common to all agents, also in wall-clock mode, where each
      // agent's own step count runs on its own timer).
      groups_.poll(runtime::wall_seconds(), std::max(clock_step_, acted_));
      logic_.on_membership(agent::membership_of(groups_.member(), refused_, refusal_));
      if (stop_) break;
      if (world_lost()) {
        log_->error("lost the field service: no clock for {:.1f} s{}", world_allowance_s(),
                    clock_step_ > 0 ? "" : " before the world's first step");
        rc = runtime::kExitLostWorld;
        reason_ = "lost_world";
        break;
      }
      if (sc_.clock.lockstep) {
        // Act at the world's step once the reply to the previous pose is in (or marked lost).
        while (clock_step_ > acted_ && replied_through_ > acted_)
          if (!act(pending_ ? *pending_ : (clock_step_ > acted_ + 1 ? clock_step_ : acted_ + 1), false)) break;
      } else if (clock_step_ > 0) {
        const auto now = Clock::now();
        if (!next_tick) next_tick = now;
        if (now >= *next_tick) {
          act(acted_ + 1, true);
          // A step more than a period late is not caught up on with a burst of steps (that
          // would flood the world and the peers exactly when the machine is short of time):
          // the timer starts again from now.
          *next_tick += period;
          if (now - *next_tick > period) {
            ++late_steps_;
            *next_tick = now + period;
          }
        }
      }
    }
    finish();
    return rc;
  }

 private:
  static agent::AgentConfig config(const scenario::Scenario& sc, msg::AgentId id, std::uint32_t incarnation,
                                   const std::optional<Vec3>& start_at) {
    agent::AgentConfig c = agent::config_from_scenario(sc, id, incarnation);
    if (start_at) c.start = *start_at;
    return c;
  }

  void take_inputs() {
    const auto& cfg = logic_.config();
    for (auto& s : readings_.take()) {
      if (!s.valid) continue;
      const msg::Reading& r = s.data;
      if (r.agent_id != cfg.id || r.incarnation != cfg.incarnation) continue;
      if (r.step >= replied_through_) replied_through_ = r.step + 1;
      if (r.dropped) { ++dropped_; continue; }
      if (!std::isfinite(r.value)) {
        log_->warn("ignoring a reading with a non-finite value at step {}", r.step);
        continue;
      }
      if (sc_.clock.lockstep)
        buffered_.emplace(std::make_pair(r.deliver_step, r.step), r);
      else
        logic_.on_reading(r);
    }
    for (auto& s : clock_.take()) {
      if (!s.valid) {
        if (!s.alive) world_gone_since_ = Clock::now();
        continue;
      }
      last_world_heard_ = Clock::now();
      world_gone_since_.reset();
      clock_step_ = std::max(clock_step_, s.data.step);
      if (s.data.stop) {
        stop_ = true;
        reason_ = s.data.reason;
      }
    }
    bool peers_changed = false;
    const double now_s = runtime::wall_seconds();
    for (auto& s : peer_poses_.take()) {
      groups_.on_pose_sample(s, now_s);
      if (!s.valid) {
        // A peer whose pose instance is no longer alive (its process died or left): a waiting
        // step stops waiting for it.
        if (!s.alive) peers_changed |= live_peers_.erase(s.data.agent_id) > 0;
        continue;
      }
      if (s.data.agent_id != cfg.id) {
        logic_.on_peer_pose(s.data);
        seen_peers_.insert(s.data.agent_id);
        peers_changed |= live_peers_.insert(s.data.agent_id).second;
      }
    }
    if (peers_changed) logic_.set_live_peers(live_peers_);
    if (coop_) {
      for (auto& s : coop_->measurements.take())
        if (s.valid && s.data.agent_id != cfg.id) logic_.on_peer_measurement(s.data);
      for (auto& s : coop_->estimates.take())
        if (s.valid && s.data.estimator_id != cfg.id) logic_.on_group_estimate(s.data);
      for (auto& s : coop_->switches.take())
        if (s.valid && s.data.agent_id != cfg.id) logic_.on_switch(s.data);
    }
    if (!ready_reported_ && seen_peers_.size() + 1 >= static_cast<std::size_t>(sc_.agents.count)) {
      ready_reported_ = true;
      ready_s_ = std::chrono::duration<double>(Clock::now() - started_).count();
      event("agent_ready", fmt::format(R"({{"agent":{},"ready_s":{:.4f}}})", cfg.id, ready_s_));
      log_->info("matched all {} peers after {:.3f} s", seen_peers_.size(), ready_s_);
    }
  }

  // Before the first pose (which the world waits for): with a strategy that uses peers, wait until
  // our readers have matched every agent's writers (ours included) of the topics the strategy
  // waits on: group messages (a request for help at step 0 must reach every candidate), poses and
  // measurements (a team strategy steps on every live agent's measurement, and a peer that it has
  // not seen yet once the world runs at hundreds of steps a second could be left out of a step by
  // this agent and not by the others). Discovery of one topic can lag behind another's on a loaded
  // machine (a lost discovery packet waits for the next heartbeat, deploy/cyclonedds.xml). A
  // restarted agent joins a running world and does not wait; after kPeerWaitS it goes on
  // regardless. False if interrupted.
  bool wait_for_peers() {
    const auto& cfg = logic_.config();
    const bool forms_groups = logic_.uses_peers() || scripted_.has_value();
    if (!forms_groups || cfg.incarnation > 0) return true;
    const auto need = static_cast<std::uint32_t>(sc_.agents.count);
    const auto matched = [&] {
      return std::min({groups_.matched_writers(), peer_poses_.matched_writers(),
                       coop_ ? coop_->measurements.matched_writers() : need});
    };
    const auto deadline = Clock::now() + std::chrono::duration<double>(kPeerWaitS);
    while (matched() < need) {
      if (runtime::stop_requested()) return false;
      if (Clock::now() >= deadline) {
        log_->warn("after {:.0f} s, matched {} of {} agents' group, {} pose and {} measurement writers; starting anyway",
                   kPeerWaitS, groups_.matched_writers(), need, peer_poses_.matched_writers(),
                   coop_ ? coop_->measurements.matched_writers() : need);
        return true;
      }
      waitset_.wait(std::chrono::milliseconds(10));
      take_inputs();
      groups_.poll(runtime::wall_seconds(), 0);
    }
    log_->debug("matched every agent's group, pose and measurement writers after {:.3f} s",
                std::chrono::duration<double>(Clock::now() - started_).count());
    return true;
  }

  // How long the field service may be silent (or its clock writer gone) before the agent gives
  // up. Until the world's first step: the whole start-up of the swarm (the world waits up to its
  // start timeout for every agent's first pose, and in a run of a hundred processes discovery
  // traffic can hold up the clock's once-a-second repeats, or a peer's lease, for seconds; an
  // agent that gave up then would never be seen). From the first step on: world_timeout_s, and
  // 1 s after the clock writer left.
  double world_allowance_s() const { return clock_step_ > 0 ? world_timeout_s_ : std::max(world_timeout_s_, 90.0); }
  bool world_lost() const {
    const auto allowance = std::chrono::duration<double>(world_allowance_s());
    if (world_gone_since_ && Clock::now() - *world_gone_since_ > (clock_step_ > 0 ? std::chrono::duration<double>(1.0) : allowance))
      return true;
    return Clock::now() - last_world_heard_ > allowance;
  }

  // Advance step k; true once its pose is out. A strategy that uses its peers' data of step k-1
  // waits for it (lock-step); after half of clock.step_timeout_s of waiting it goes on with what
  // it has (half: well before the world would declare it dead, a full step_timeout_s after the
  // clock of this step).
  bool act(Step k, bool force) {
    if (!pending_ || *pending_ != k) {
      // Release the readings delivered before this step (deliver_step < k), oldest first.
      while (!buffered_.empty() && buffered_.begin()->first.first < k) {
        logic_.on_reading(buffered_.begin()->second);
        buffered_.erase(buffered_.begin());
      }
      pending_ = k;
      wait_started_ = Clock::now();
      wait_warned_ = false;
    }
    const double waited = std::chrono::duration<double>(Clock::now() - wait_started_).count();
    if (!force && waited > 0.5 * sc_.clock.step_timeout_s) {
      force = true;
      ++forced_steps_;
      log_->warn("step {}: gave up waiting after {:.1f} s for {}; acting on what has arrived", k, waited, waiting_for_);
      event("step_forced", nlohmann::json{{"agent", logic_.config().id}, {"step", k}, {"waited_s", waited},
                                          {"waiting_for", waiting_for_}}.dump());
    }
    const double t = static_cast<double>(k) * sc_.clock.dt;
    agent::Progress pr = logic_.advance(k, t, force);
    publish(pr.out);
    if (!pr.done) {
      waiting_for_ = pr.waiting_for;
      if (!wait_warned_ && waited > 1.0) {
        wait_warned_ = true;
        log_->info("step {}: waiting for {}", k, pr.waiting_for);
      }
      return false;
    }
    pending_.reset();
    publish_pose(pr.out.pose);
    acted_ = k;
    // Scripted request for help (--request-help STEP:NMIN, for tests and fault runs); the
    // switching strategy asks through the logic (StepOutput::help).
    if (scripted_ && !requested_ && k >= scripted_->step) {
      requested_ = true;
      groups_.request_help(scripted_->n_min, runtime::wall_seconds(),
                           fmt::format("scripted --request-help {}:{}", scripted_->step, scripted_->n_min));
    }
    return true;
  }

  void publish(agent::StepOutput& out) {
    if (!coop_ && (!out.estimates.empty() || !out.switches.empty()))
      throw std::logic_error("a gradient agent produced a group estimate or a switch");
    for (const auto& m : out.measurements) measurement_writer_.write(m);
    for (const auto& e : out.estimates) coop_->estimate_writer.write(e);
    for (const auto& s : out.switches) {
      coop_->switch_writer.write(s);
      log_->info("switch at step {}: {} -> {} ({})", s.step, msg::to_string(s.from), msg::to_string(s.to), s.reason);
    }
    for (const auto& e : out.events) event(e.kind, e.detail);
    if (out.help) groups_.request_help(out.help->n_min, runtime::wall_seconds(), out.help->reason, out.help->candidates);
    if (out.dissolve) groups_.dissolve(runtime::wall_seconds(), "SNR back-switch (Alg. 6.2.1)");
    if (out.merge) groups_.request_merge(out.merge->other_group, out.merge->other_leader, runtime::wall_seconds(), out.merge->reason);
    if (out.help || out.dissolve || out.merge) logic_.on_membership(agent::membership_of(groups_.member(), refused_, refusal_));
  }

  void publish_pose(msg::Pose p) {
    p.group_id = groups_.group_id();
    groups_.on_own_pose(p, runtime::wall_seconds());
    pose_writer_.write(p);
    if (trajectory_.size() < kMaxTrajectory) trajectory_.push_back({p.position.x(), p.position.y(), p.position.z()});
  }

  void event(const std::string& kind, const std::string& detail) {
    msg::Event e;
    e.source_id = logic_.config().id + 1;  // 0 is the field service
    e.seq = ++event_seq_;
    e.step = acted_;
    e.time_s = runtime::wall_seconds();
    e.component = "agent";
    e.kind = kind;
    e.detail = detail;
    events_.write(e);
  }

  void finish() {
    const auto& cfg = logic_.config();
    const msg::Pose& p = logic_.pose();
    log_->info("agent {} ends at step {} ({}) at ({:.3f}, {:.3f}, {:.3f})", cfg.id, acted_, reason_, p.position.x(),
               p.position.y(), p.position.z());
    const std::string name = "agent-" + std::to_string(cfg.id);
    nlohmann::json topics = {{"swarm/pose", {{"written", pose_writer_.written()}, {"received", 0}}},
                             {"swarm/measurement", {{"written", measurement_writer_.written()}, {"received", coop_ ? coop_->measurements.received() : 0}}},
                             {"swarm/group/estimate", {{"written", coop_ ? coop_->estimate_writer.written() : 0}, {"received", coop_ ? coop_->estimates.received() : 0}}},
                             {"swarm/switch", {{"written", coop_ ? coop_->switch_writer.written() : 0}, {"received", coop_ ? coop_->switches.received() : 0}}},
                             {"swarm/reading", {{"received", readings_.received()}, {"dropped", dropped_}}},
                             {"swarm/clock", {{"received", clock_.received()}}},
                             {"swarm/event", {{"written", events_.written() + 1}}}};
    topics.update(groups_.topics_report());
    topics[peer_poses_.topic()]["received"] = peer_poses_.received();
    nlohmann::json rep = {
        {"process", name},
        {"agent", cfg.id},
        {"pid", ::getpid()},
        {"steps", acted_},
        {"reason", reason_},
        {"final_position", {p.position.x(), p.position.y(), p.position.z()}},
        {"trajectory", trajectory_},  // position at every step from 0 (at most kMaxTrajectory)
        {"mode", msg::to_string(p.mode)},
        {"strategy", agent::to_string(cfg.strategy)},
        {"forced_steps", forced_steps_},
        {"late_steps", late_steps_},
        {"n_min", logic_.last_n_min()},
        {"ready_s", ready_reported_ ? nlohmann::json(ready_s_) : nlohmann::json(nullptr)},
        {"rss_mb", runtime::rss_mb()},
        {"topics", topics},
        {"groups", groups_.groups_report(runtime::wall_seconds())},
    };
    runtime::write_report(run_dir_, name, rep);
    msg::PublisherReport pr;
    pr.process = name;
    pr.pid = static_cast<std::uint32_t>(::getpid());
    pr.counts = {{"swarm/pose", pose_writer_.written(), logic_.uses_peers() ? peer_poses_.received() : 0, 0},
                 {"swarm/measurement", measurement_writer_.written(), 0, 0},
                 {"swarm/reading", 0, readings_.received(), dropped_},
                 {"swarm/group/msg", groups_.messages_written(), groups_.messages_received(), 0}};
    report_.write(pr);
    event("agent_stopped", fmt::format(R"({{"agent":{},"reason":"{}"}})", cfg.id, reason_));
  }

  const scenario::Scenario& sc_;
  agent::AgentLogic logic_;
  std::shared_ptr<spdlog::logger> log_;
  std::string run_dir_;
  double world_timeout_s_;
  Clock::time_point started_ = Clock::now();

  dds::Participant participant_;
  dds::Writer<msg::Pose> pose_writer_;
  dds::Writer<msg::Event> events_;
  dds::Writer<msg::PublisherReport> report_;
  dds::Reader<msg::Reading> readings_;
  dds::Reader<msg::Clock> clock_;
  // Peers' poses: every step's (swarm/pose) for a strategy that uses its peers; otherwise only
  // their presence (swarm/presence, a few times a second), which is all the group service needs
  // to pick candidates. A gradient agent of a 128-agent run no longer takes 127 poses a step.
  class PeerPoses {
   public:
    PeerPoses(dds::Participant& p, bool every_step) {
      if (every_step) every_step_.emplace(p);
      else presence_.emplace(p);
    }
    void attach(dds::WaitSet& ws) {
      if (every_step_) ws.attach(*every_step_);
      else ws.attach(*presence_);
    }
    std::vector<dds::Sample<msg::Pose>> take() { return every_step_ ? every_step_->take() : presence_->take(); }
    std::uint64_t received() const { return every_step_ ? every_step_->received() : presence_->received(); }
    std::uint32_t matched_writers() const { return every_step_ ? every_step_->matched_writers() : presence_->matched_writers(); }
    const char* topic() const { return every_step_ ? dds::Topic<msg::Pose>::name : dds::PresenceTopic::name; }

   private:
    std::optional<dds::Reader<msg::Pose>> every_step_;
    std::optional<dds::Reader<msg::Pose, dds::PresenceTopic>> presence_;
  };
  PeerPoses peer_poses_;
  // Every agent publishes its readings as measurements (the recording's field samples). Reading
  // peers' measurements, and the group estimates and switches, only a strategy that uses peers
  // does (not gradient): an endpoint that is never used still costs discovery with every process
  // of the run (SEDP, a match per peer, memory), which is what a run of a hundred processes runs
  // short of.
  dds::Writer<msg::Measurement> measurement_writer_;
  struct CoopEndpoints {
    explicit CoopEndpoints(dds::Participant& p) : measurements(p), estimates(p), switches(p), estimate_writer(p), switch_writer(p) {}
    dds::Reader<msg::Measurement> measurements;
    dds::Reader<msg::GroupEstimate> estimates;
    dds::Reader<msg::SwitchRequest> switches;
    dds::Writer<msg::GroupEstimate> estimate_writer;
    dds::Writer<msg::SwitchRequest> switch_writer;
  };
  std::optional<CoopEndpoints> coop_;
  dds::WaitSet waitset_;
  groups::GroupShell groups_;
  std::optional<groups::ScriptedRequest> scripted_;
  bool requested_ = false;
  std::set<msg::AgentId> live_peers_;
  std::uint64_t refused_ = 0;
  std::string refusal_;
  std::optional<Step> pending_;  // the step being advanced (waiting for peers' data)
  Clock::time_point wait_started_;
  bool wait_warned_ = false;
  std::string waiting_for_;
  std::uint64_t forced_steps_ = 0;
  std::uint64_t late_steps_ = 0;  // wall clock: steps whose timer had fallen behind by more than a period

  static constexpr std::size_t kMaxTrajectory = 20000;
  static constexpr double kPeerWaitS = 10.0;
  std::vector<std::array<double, 3>> trajectory_;
  std::multimap<std::pair<Step, Step>, msg::Reading> buffered_;  // by (deliver_step, step)
  std::set<msg::AgentId> seen_peers_;
  Step clock_step_ = 0;
  Step acted_ = 0;
  Step replied_through_ = 0;  // replies received for every pose step < this
  bool stop_ = false;
  std::string reason_ = "stopped";
  bool ready_reported_ = false;
  double ready_s_ = 0.0;
  std::uint64_t dropped_ = 0, event_seq_ = 0;
  Clock::time_point last_world_heard_;
  std::optional<Clock::time_point> world_gone_since_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm-agent: one agent of a swarm, its own process. Publishes its pose and measurements over\n"
      "DDS, receives its readings from the field service, and runs the scenario's strategy. Started by\n"
      "`swarm run`; run it yourself (one per container, machine or robot) with the same scenario file.",
      "swarm-agent"};
  std::string scenario_path;
  unsigned id = 0;
  std::uint32_t incarnation = 0;
  std::optional<int> agents;
  std::optional<std::uint64_t> seed;
  double world_timeout = 10.0;
  std::string request_help;
  std::vector<double> start_at;
  runtime::ProcessFlags flags;
  app.add_option("--id", id, "this agent's id, 0..agents-1")->required();
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--agents", agents, "number of agents (overrides the scenario)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed (overrides the scenario)");
  app.add_option("--incarnation", incarnation, "restart count of this agent (fault runs)")->capture_default_str();
  app.add_option("--world-timeout", world_timeout, "seconds without the field service's clock before giving up, from the world's first step on (before it: this or 90 s, whichever is longer, for the start-up of a large swarm)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--request-help", request_help,
                 "STEP:NMIN: ask for a group of NMIN agents at step STEP (scripted trigger for tests and fault runs)")
      ->check(groups::check_scripted_request);
  app.add_option("--start-at", start_at,
                 "X,Y[,Z]: start here instead of the scenario's start (a restarted agent resumes where it was)")
      ->delimiter(',')
      ->expected(2, 3);
  runtime::add_process_flags(app, flags);
  return runtime::run_process(app, argc, argv, [&](std::shared_ptr<spdlog::logger>& log) {
    const scenario::Scenario sc = runtime::load_scenario(scenario_path, agents, seed);
    const std::string name = "agent-" + std::to_string(id);
    const std::string uri = runtime::apply_process_flags(flags);
    log = runtime::setup_logging({name, flags.run_dir + "/" + name + ".log", flags.log_level, true});
    log->info("swarm-agent pid {} scenario {} (DDS config {})", ::getpid(), sc.source_path, uri);
    std::optional<groups::ScriptedRequest> scripted;
    if (!request_help.empty()) scripted = groups::parse_scripted_request(request_help);
    std::optional<Vec3> at;
    if (!start_at.empty()) {
      for (double v : start_at)
        if (!std::isfinite(v)) throw std::invalid_argument("--start-at: coordinates must be finite numbers");
      at = Vec3(start_at[0], start_at[1], start_at.size() > 2 ? start_at[2] : 0.0);
    }
    AgentShell shell(sc, id, incarnation, log, flags.run_dir, world_timeout, scripted, at);
    return shell.run();
  });
}
