// swarm-field-service: the world of a swarm run, its own process and the only holder of ground
// truth. It answers every agent pose with a noisy, delayed reading (swarm_field's World), runs
// the lock-step clock, and decides with the referee when the mission is over.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <queue>
#include <set>
#include <thread>

#include "swarm/dds/topics.hpp"
#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace {
using namespace swarm;
using Clock = std::chrono::steady_clock;
using msg::AgentId;
using msg::Step;

struct AgentState {
  std::uint32_t incarnation = 0;
  bool alive = true;
  bool joined = false;  // takes part in the lock-step barrier
  Step last_pose_step = 0;
  msg::Pose last_pose;
  Clock::time_point last_heard;
};

struct PendingReply {
  Clock::time_point due;
  msg::Reading reading;
  bool operator>(const PendingReply& o) const { return due > o.due; }
};

class FieldService {
 public:
  FieldService(scenario::Scenario sc, std::shared_ptr<spdlog::logger> log, double start_timeout_s,
               std::string run_dir, double recorder_wait_s)
      : sc_(std::move(sc)),
        log_(std::move(log)),
        world_(sc_.world, sc_.seed),
        referee_(sc_.stop, world_.field()),
        start_timeout_s_(start_timeout_s),
        run_dir_(std::move(run_dir)),
        recorder_wait_s_(recorder_wait_s),
        participant_(),
        poses_(participant_),
        clock_writer_(participant_),
        events_(participant_),
        report_(participant_),
        waitset_(participant_) {
    waitset_.attach(poses_);
    // The scenario's agents' reading writers now, not at their first reading: discovery (the
    // recorder's, the agents') then runs while the agents start, and the first readings are not
    // left to a late match. An agent id beyond the scenario's count gets its writer when it appears.
    for (int i = 0; i < sc_.agents.count; ++i) {
      const auto id = static_cast<AgentId>(i);
      reading_writers_[id] = std::make_unique<dds::Writer<msg::Reading>>(participant_, dds::agent_partition(id));
    }
    if (!sc_.world.targets.empty()) targets_.emplace(participant_);  // tracking: the targets' true paths, for the record
    runtime::set_stop_callback([this](int) { participant_.interrupt(); });
  }

  int run() {
    const auto expected = static_cast<std::size_t>(sc_.agents.count);
    log_->info("world: field {} (dims {}), {} agents expected, {} clock, seed {}", world_.field().kind(),
               world_.field().dims(), expected, sc_.clock.lockstep ? "lock-step" : "wall-clock", sc_.seed);
    publish_clock(0, false, "");
    event("world_started", 0, "{}");

    // Startup: every expected agent announces itself with its step-0 pose.
    const auto start_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   std::chrono::duration<double>(start_timeout_s_));
    while (!runtime::stop_requested() && live_count() < expected && Clock::now() < start_deadline) pump(ms20);
    if (runtime::stop_requested()) return finish(0, "interrupted", runtime::kExitInterrupted);
    if (live_count() == 0) {
      log_->error("no agent appeared within {:.1f} s", start_timeout_s_);
      return finish(0, "no_agents", runtime::kExitFailure);
    }
    if (live_count() < expected)
      log_->warn("only {} of {} agents appeared within {:.1f} s; starting with those", live_count(), expected,
                 start_timeout_s_);
    for (auto& [id, a] : agents_) {
      a.joined = a.alive;
      a.last_heard = Clock::now();  // the step timeout counts from the start, not from step 0
    }
    log_->info("all {} agents present after {:.3f} s", live_count(), seconds_since(started_));
    if (recorder_wait_s_ > 0.0) wait_for_recorder();
    if (runtime::stop_requested()) return finish(0, "interrupted", runtime::kExitInterrupted);
    return sc_.clock.lockstep ? run_lockstep() : run_wallclock();
  }

 private:
  using Ms = std::chrono::milliseconds;
  static constexpr Ms ms20{20};
  static constexpr std::chrono::microseconds kSpin{300};

  // One pass of I/O: take poses, answer them, publish replies that are due. Waits at most `wait`.
  // A delayed reply is waited for in the waitset until kSpin before it is due and then spun for
  // (at most kSpin of CPU per due time): a waitset timeout wakes 100-400 us late on a busy 2-core
  // machine, the spin a few us.
  void pump(Clock::duration wait) {
    const auto now = Clock::now();
    auto until = now + wait;
    if (!pending_.empty()) until = std::min(until, pending_.top().due - kSpin);
    if (until > now) waitset_.wait(until - now);
    for (auto& s : poses_.take()) on_pose(s);
    if (!pending_.empty() && pending_.top().due - Clock::now() <= kSpin)
      while (Clock::now() < pending_.top().due) {
      }
    flush_due();
    // Heartbeat: while the world waits (for agents to appear, or for a slow agent), it repeats
    // the current clock every second so that agents can tell a waiting world from a dead one.
    if (Clock::now() - last_clock_sent_ > std::chrono::seconds(1)) publish_clock(clock_step_, false, "");
  }

  void on_pose(const dds::Sample<msg::Pose>& s) {
    const AgentId id = s.data.agent_id;
    if (!s.valid) {
      if (!s.alive) {
        auto it = agents_.find(id);
        if (it != agents_.end() && it->second.alive) {
          it->second.alive = false;
          log_->warn("agent {} is gone (its pose writer left or its lease expired)", id);
          event("agent_lost", clock_step_, fmt::format(R"({{"agent":{}}})", id));
        }
      }
      return;
    }
    const msg::Pose& p = s.data;
    if (id >= static_cast<AgentId>(sc_.agents.count)) {
      log_->warn("ignoring pose from agent {}: the scenario has agents 0..{}", id, sc_.agents.count - 1);
      return;
    }
    if (!std::isfinite(p.position.x()) || !std::isfinite(p.position.y()) || !std::isfinite(p.position.z())) {
      log_->warn("ignoring pose of agent {} at step {}: position is not finite", id, p.step);
      return;
    }
    auto [it, fresh] = agents_.try_emplace(id);
    AgentState& a = it->second;
    if (!fresh && p.incarnation < a.incarnation) return;  // a stale incarnation
    if (!fresh && p.incarnation == a.incarnation && a.alive && p.step <= a.last_pose_step && a.last_pose_step > 0)
      return;  // duplicate
    if (fresh || p.incarnation != a.incarnation || !a.alive) {
      if (!fresh) log_->info("agent {} is back (incarnation {})", id, p.incarnation);
      a = AgentState{};
      a.incarnation = p.incarnation;
      a.joined = false;  // joins the barrier from the next step
      answered_[id] = 0;
      if (!fresh) event("agent_joined", clock_step_, fmt::format(R"({{"agent":{},"incarnation":{}}})", id, p.incarnation));
    }
    a.alive = true;
    a.last_pose_step = p.step;
    a.last_pose = p;
    a.last_heard = Clock::now();
    ++poses_received_;
    answer(p, s.source_timestamp_ns);
  }

  // A delayed reading is due `delay` after the agent published its pose (the DDS source
  // timestamp; the same machine's clock), and counts as taken then: the time the pose spent in
  // transit and in our reader counts toward the delay instead of adding to it. At most the whole
  // delay: a pose that waited for discovery (a late match) is answered as if it had just arrived.
  void answer(const msg::Pose& p, std::int64_t published_ns) {
    // (The system clock, as DDS stamps it; runtime::wall_seconds() carries a skew fault's offset.)
    const std::int64_t now_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    const field::Answer ans = world_.answer(p, runtime::wall_seconds());
    const double delay_s = ans.delay_ms / 1000.0;
    const double age_s = published_ns > 0 ? std::clamp(static_cast<double>(now_ns - published_ns) * 1e-9, 0.0, delay_s) : 0.0;
    msg::Reading r = ans.reading;
    r.incarnation = p.incarnation;
    r.taken_time_s -= age_s;
    if (ans.dropped) {
      ++dropped_;
      if (!sc_.clock.lockstep) return;  // lost: never delivered
      // Lock-step: a marker tells the agent its reading was lost, so that the barrier does not
      // wait for it and the run stays reproducible. The agent's logic never sees it.
      r.dropped = true;
      publish_reading(r);
      return;
    }
    const double wait_s = delay_s - age_s;
    if (wait_s <= 0.0) {
      publish_reading(r);
    } else {
      pending_.push(PendingReply{Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s)), r});
    }
  }

  void flush_due() {
    const auto now = Clock::now();
    while (!pending_.empty() && pending_.top().due <= now) {
      msg::Reading r = pending_.top().reading;
      pending_.pop();
      publish_reading(r);
    }
  }

  void publish_reading(msg::Reading& r) {
    r.delivered_time_s = runtime::wall_seconds();
    auto& w = reading_writers_[r.agent_id];
    if (!w) w = std::make_unique<dds::Writer<msg::Reading>>(participant_, dds::agent_partition(r.agent_id));
    w->write(r);
    ++readings_written_;
    answered_[r.agent_id] = std::max(answered_[r.agent_id], r.step + 1);  // replies through step
  }

  std::size_t live_count() const {
    return static_cast<std::size_t>(std::count_if(agents_.begin(), agents_.end(), [](const auto& kv) { return kv.second.alive; }));
  }

  std::vector<msg::Pose> live_poses() const {
    std::vector<msg::Pose> out;
    for (const auto& [id, a] : agents_)
      if (a.alive) out.push_back(a.last_pose);
    return out;
  }

  // Lock-step: step k is over when every joined live agent has posed k and its reply is out.
  bool step_done(Step k) {
    const auto now = Clock::now();
    const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sc_.clock.step_timeout_s));
    bool done = true;
    for (auto& [id, a] : agents_) {
      if (!a.alive || !a.joined) continue;
      const bool posed = a.last_pose_step >= k;
      const bool replied = answered_[id] > k;
      if (posed && replied) continue;
      // Silent since its last pose or since this step's clock, whichever is later: a step that
      // waited for a dead agent must not count against the live ones.
      if (!posed && now - std::max(a.last_heard, step_started_) > timeout) {
        a.alive = false;
        log_->warn("agent {} silent for {:.1f} s at step {}: declared dead", id, sc_.clock.step_timeout_s, k);
        event("agent_timeout", k, fmt::format(R"({{"agent":{},"timeout_s":{}}})", id, sc_.clock.step_timeout_s));
        continue;
      }
      done = false;
    }
    return done;
  }

  Clock::time_point step_started_{};  // lock-step: when the clock of the current step went out

  int run_lockstep() {
    Step k = 0;
    // Step 0 is over when every agent's start pose has been answered.
    while (!runtime::stop_requested() && !step_done(0)) pump(ms20);
    publish_target(0);  // now that every agent (and the recorder, which the launcher starts first) is here
    for (;;) {
      if (runtime::stop_requested()) return finish(k, "interrupted", runtime::kExitInterrupted);
      if (live_count() == 0) return finish(k, "all_agents_lost", runtime::kExitFailure);
      const mission::Verdict v = referee_.judge(k, live_poses());
      if (v.stop) return finish(k, v.reason, runtime::kExitOk);
      ++k;
      for (auto& [id, a] : agents_) a.joined = a.joined || a.alive;  // returning agents join
      publish_clock(k, false, "");
      publish_target(k);
      step_started_ = Clock::now();
      while (!runtime::stop_requested() && !step_done(k)) pump(ms20);
    }
  }

  int run_wallclock() {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / sc_.clock.rate_hz));
    auto next = Clock::now();
    Step k = 0;
    publish_target(0);
    for (;;) {
      if (runtime::stop_requested()) return finish(k, "interrupted", runtime::kExitInterrupted);
      if (live_count() == 0) return finish(k, "all_agents_lost", runtime::kExitFailure);
      if (Clock::now() >= next) {
        const mission::Verdict v = referee_.judge(k, live_poses());
        if (v.stop) return finish(k, v.reason, runtime::kExitOk);
        ++k;
        publish_clock(k, false, "");
        publish_target(k);
        next += period;
      }
      pump(std::max<Clock::duration>(Clock::duration::zero(), next - Clock::now()));
    }
  }

  void publish_clock(Step k, bool stop, const std::string& reason) {
    clock_step_ = k;
    last_clock_sent_ = Clock::now();
    msg::Clock c;
    c.world_id = 0;
    c.step = k;
    c.dt = sc_.clock.dt;
    c.time_s = sc_.clock.lockstep ? static_cast<double>(k) * sc_.clock.dt : runtime::wall_seconds();
    c.live_agents = static_cast<std::uint32_t>(live_count());
    c.lockstep = sc_.clock.lockstep;
    c.stop = stop;
    c.reason = reason;
    clock_writer_.write(c);
  }

  // The start-up gate of a recorded run (docs/RECORDING.md): the world's first step waits until the
  // recorder has stored a pose of every agent present (RUN_DIR/recorder.seen.json "poses_from")
  // and one of our clock samples ("clock_from"; the heartbeat below publishes one every second)
  // and of our readings for every agent we have answered ("readings_for": one reading writer per
  // agent), so that a late discovery between the recorder and one agent, or one of our writers,
  // cannot lose that writer's first steps (seen in CI and here: "1 of 36 swarm/clock samples" and
  // "1 of 102 swarm/reading samples from field_service", a writer matched after more steps than
  // its transient-local depth). Poses are answered meanwhile. After recorder_wait_s the run goes
  // on, with a warning naming who is unseen.
  void wait_for_recorder() {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(recorder_wait_s_));
    const std::string path = run_dir_ + "/recorder.seen.json";
    std::vector<AgentId> unseen;
    std::set<AgentId> read;
    bool clock_seen = false;
    while (!runtime::stop_requested()) {
      std::set<std::string> seen;
      {
        std::ifstream f(path);
        const nlohmann::json j = f ? nlohmann::json::parse(f, nullptr, false) : nlohmann::json();
        if (j.is_object() && j.contains("poses_from") && j["poses_from"].is_array())
          for (const auto& p : j["poses_from"])
            if (p.is_string()) seen.insert(p.get<std::string>());
        if (j.is_object() && j.contains("clock_from") && j["clock_from"].is_array())
          for (const auto& p : j["clock_from"]) clock_seen = clock_seen || p == "field_service";
        read.clear();
        if (j.is_object() && j.contains("readings_for") && j["readings_for"].is_array())
          for (const auto& a : j["readings_for"])
            if (a.is_number_unsigned()) read.insert(a.get<AgentId>());
      }
      unseen.clear();
      for (const auto& [id, a] : agents_) {
        const auto answered = answered_.find(id);
        const bool reading_out = answered != answered_.end() && answered->second > 0;  // (a wall-clock drop sends none)
        if (a.alive && (!seen.count("agent-" + std::to_string(id)) || (reading_out && !read.count(id)))) unseen.push_back(id);
      }
      if (unseen.empty() && clock_seen) {
        log_->info("the recorder has every agent after {:.3f} s", seconds_since(started_));
        return;
      }
      if (Clock::now() >= deadline) break;
      pump(ms20);
    }
    if (runtime::stop_requested()) return;
    std::string who;
    for (const AgentId id : unseen) who += (who.empty() ? "" : ", ") + std::to_string(id);
    if (!unseen.empty())
      log_->warn("the recorder has not stored a pose of agent(s) {}, or our reading for it, after {:.1f} s; the world "
                 "starts without waiting longer (their first samples may be missing from the recording)",
                 who, recorder_wait_s_);
    if (!clock_seen)
      log_->warn("the recorder has not stored a clock sample of the world after {:.1f} s; the world starts without "
                 "waiting longer (its first steps may be missing from the recording)",
                 recorder_wait_s_);
  }

  // Tracking: the target's true state at step k (the state its bearings of step k were taken of).
  void publish_target(Step k) {
    if (!targets_) return;
    for (const auto& t : world_.targets_at(k)) targets_->write(t);
  }

  void event(const std::string& kind, Step k, const std::string& detail, int severity = 0) {
    msg::Event e;
    e.source_id = 0;
    e.seq = ++event_seq_;
    e.step = k;
    e.time_s = runtime::wall_seconds();
    e.component = "field_service";
    e.kind = kind;
    e.severity = severity;
    e.detail = detail;
    events_.write(e);
  }

  int finish(Step k, const std::string& reason, int code) {
    // Deliver what is still in flight, then tell everyone to stop.
    while (!pending_.empty()) {
      std::this_thread::sleep_until(pending_.top().due);
      flush_due();
    }
    publish_clock(k, true, reason);
    const mission::Verdict v = referee_.judge(k, live_poses());
    log_->info("stop at step {}: {} (closest agent {:.3f} from the source)", k, reason, v.min_distance);
    event("world_stopped", k, fmt::format(R"({{"reason":"{}","min_distance":{}}})", reason, v.min_distance));
    // Give agents a moment to see the stop before this participant goes away.
    const auto deadline = Clock::now() + std::chrono::seconds(3);
    while (live_count() > 0 && Clock::now() < deadline) {
      waitset_.wait(std::chrono::milliseconds(20));
      for (auto& s : poses_.take())
        if (!s.valid && !s.alive) agents_[s.data.agent_id].alive = false;
    }
    nlohmann::json rep = {
        {"process", "field_service"},
        {"pid", ::getpid()},
        {"steps", k},
        {"reason", reason},
        {"rss_mb", runtime::rss_mb()},
        {"topics",
         {{"swarm/pose", {{"received", poses_received_}}},
          {"swarm/reading", {{"written", readings_written_}, {"dropped", dropped_}}},
          {"swarm/clock", {{"written", clock_writer_.written()}}},
          {"swarm/event", {{"written", events_.written()}}}}},
    };
    if (targets_) rep["topics"]["swarm/target"] = {{"written", targets_->written()}};
    runtime::write_report(run_dir_, "field_service", rep);
    msg::PublisherReport pr;
    pr.process = "field_service";
    pr.pid = static_cast<std::uint32_t>(::getpid());
    pr.counts = {{"swarm/reading", readings_written_, 0, dropped_},
                 {"swarm/clock", clock_writer_.written(), 0, 0},
                 {"swarm/pose", 0, poses_received_, 0}};
    if (targets_) pr.counts.push_back({"swarm/target", targets_->written(), 0, 0});
    report_.write(pr);
    return code;
  }

  double seconds_since(Clock::time_point t) const { return std::chrono::duration<double>(Clock::now() - t).count(); }

  scenario::Scenario sc_;
  std::shared_ptr<spdlog::logger> log_;
  field::World world_;
  mission::Referee referee_;
  double start_timeout_s_;
  std::string run_dir_;
  double recorder_wait_s_;  // 0: no recorder to wait for
  Clock::time_point started_ = Clock::now();
  Step clock_step_ = 0;                 // the step of the last clock published
  Clock::time_point last_clock_sent_{};

  dds::Participant participant_;
  dds::Reader<msg::Pose> poses_;
  dds::Writer<msg::Clock> clock_writer_;
  dds::Writer<msg::Event> events_;
  dds::Writer<msg::PublisherReport> report_;
  std::optional<dds::Writer<msg::TargetState>> targets_;
  dds::WaitSet waitset_;
  std::map<AgentId, std::unique_ptr<dds::Writer<msg::Reading>>> reading_writers_;

  std::map<AgentId, AgentState> agents_;
  std::map<AgentId, Step> answered_;  // replies published for steps < answered_[id]
  std::priority_queue<PendingReply, std::vector<PendingReply>, std::greater<>> pending_;
  std::uint64_t poses_received_ = 0, readings_written_ = 0, dropped_ = 0, event_seq_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm-field-service: the world of a swarm run. Answers every agent's pose with a noisy, delayed\n"
      "reading of the scenario's field, runs the lock-step clock, and stops the run when the scenario's\n"
      "stop condition holds. Started by `swarm run`; run it yourself to put the world on its own machine.",
      "swarm-field-service"};
  std::string scenario_path;
  std::optional<int> agents;
  std::optional<std::uint64_t> seed;
  double start_timeout = 60.0;
  double recorder_wait = 0.0;
  runtime::ProcessFlags flags;
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--agents", agents, "number of agents (overrides the scenario)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the noise and latency (overrides the scenario)");
  app.add_option("--start-timeout", start_timeout, "seconds to wait for every agent's first pose")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--wait-for-recorder", recorder_wait,
                 "before the first step, wait up to this many seconds until the recorder has stored a pose of "
                 "every agent (RUN_DIR/recorder.seen.json); 0 = no recorder (swarm run passes it)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  runtime::add_process_flags(app, flags);
  return runtime::run_process(app, argc, argv, [&](std::shared_ptr<spdlog::logger>& log) {
    scenario::Scenario sc = runtime::load_scenario(scenario_path, agents, seed);
    const std::string uri = runtime::apply_process_flags(flags);
    log = runtime::setup_logging({"field", flags.run_dir + "/field_service.log", flags.log_level, true});
    log->info("swarm-field-service pid {} scenario {} (DDS config {})", ::getpid(), sc.source_path, uri);
    FieldService svc(std::move(sc), log, start_timeout, flags.run_dir, recorder_wait);
    return svc.run();
  });
}
