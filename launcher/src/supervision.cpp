#include "supervision.hpp"

#include <filesystem>
#include <thread>

#include "summary.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::launcher {
namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

RunSupervision::RunSupervision(const RunOptions& opts, const LaunchPlan& plan, RunEnvironment& env, Progress& progress,
                               const mission::Referee& referee)
    : opts_(opts), plan_(plan), env_(env), progress_(progress), referee_(referee) {}

void RunSupervision::run() {
  const scenario::Scenario& sc = plan_.sc;
  progress_.message("swarm run: " + sc.name + " with " + std::to_string(plan_.agents) + " agents" +
                    (plan_.per_process > 1 ? " in " + std::to_string(plan_.packs.size()) + " processes of up to " +
                                                 std::to_string(plan_.per_process)
                                           : "") +
                    ", seed " + std::to_string(sc.seed) + " -> " + env_.run_dir());
  start_recorder();
  start_field_service();
  env_.injector().set_start_again(
      [this](const std::string& name, std::uint32_t incarnation) { return start_again(name, incarnation); });
  start_agents();
  for (const auto& [name, pid] : pids_) alive_.insert(name);
  supervise();
  wind_down();
}

void RunSupervision::start(const ChildSpec& c) {
  pids_[c.name] = env_.fault_pids()[c.name] = sup_.start(c);
  logs_[c.name] = c.log_path;
}

void RunSupervision::start_recorder() {
  const ChildSpec rc = env_.child(plan_.recorder);
  logs_[rc.name] = rc.log_path;
  env_.fault_pids()[rc.name] = recorder_sup_.start(rc);
  // (a container's start takes a podman run, longer on a loaded machine)
  const auto ready_deadline = SteadyClock::now() + std::chrono::seconds(env_.containers() ? 30 : 10);
  while (!fs::exists(fs::path(env_.run_dir()) / "recorder.ready") && SteadyClock::now() < ready_deadline &&
         !runtime::stop_requested() && recorder_sup_.running() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!fs::exists(fs::path(env_.run_dir()) / "recorder.ready"))
    progress_.message("! the recorder is not ready (see " + rc.log_path + "); the run goes on");
}

void RunSupervision::start_field_service() {
  ChildSpec world = env_.child(plan_.field_service);
  // The world's first step waits (at most 10 s) until the recorder has every agent.
  if (fs::exists(fs::path(env_.run_dir()) / "recorder.ready"))
    world.argv.insert(world.argv.end(), {"--wait-for-recorder", "10"});
  start(world);
}

pid_t RunSupervision::start_again(const std::string& name, std::uint32_t incarnation) {
  if (env_.containers()) env_.containers()->remove_current(name);  // the killed container (its address is free then)
  std::optional<Vec3> at;
  if (name != "recorder") {
    // A restarted process, not a new robot: it resumes where its last pose put it.
    const auto id = static_cast<msg::AgentId>(std::stoul(name.substr(name.find('-') + 1)));
    if (const auto it = env_.observer().poses().find(id); it != env_.observer().poses().end()) at = it->second.position;
  }
  const ChildSpec c = env_.child(restart_spec(plan_, opts_, name, incarnation, at), incarnation);
  if (name == "recorder") return env_.fault_pids()[name] = recorder_sup_.start(c);  // reopens run.db and appends
  env_.pack_of().erase(name);  // a restarted agent of a pack runs in a process of its own
  start(c);
  alive_.insert(name);
  return pids_[name];
}

void RunSupervision::start_agents() {
  const scenario::Scenario& sc = plan_.sc;
  const int domain = env_.domain();
  if (!sc.agents.external.empty()) {
    std::string ids;
    for (const int id : sc.agents.external) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    env_.log()->info("external agent(s) {}: not started here; the world waits for their poses (docs/INTEROP.md)", ids);
    progress_.message("external agent(s) " + ids + ": start them in DDS domain " + std::to_string(domain) +
                      "; the world waits for their poses (docs/INTEROP.md)");
  }
  if (sc.observers.count > 0)
    progress_.message("the world waits for " + std::to_string(sc.observers.count) +
                      " outside observer(s) in DDS domain " + std::to_string(domain) + " (docs/INTEROP.md)");
  for (const Wave& w : plan_.waves) {
    if (runtime::stop_requested()) break;
    start_wave(w);
    wait_for_wave(w);
  }
}

void RunSupervision::start_wave(const Wave& w) {
  for (const ProcessSpec& p : w.processes) {
    start(env_.child(p));
    for (const auto& [agent, pack] : plan_.pack_of)
      if (pack == p.name) {
        env_.pack_of()[agent] = pack;
        env_.fault_pids()[agent] = pids_[pack];
      }
  }
}

// Until the launcher has seen a pose of every agent of the wave (and those before it).
void RunSupervision::wait_for_wave(const Wave& w) {
  Observer& observer = env_.observer();
  // The poses the launcher has seen of the agents it started (external agents come when they come).
  const auto started_seen = [&](int last) {
    int seen = 0;
    for (const auto& [id, p] : observer.poses())
      if (static_cast<int>(id) < last && !plan_.sc.agents.is_external(static_cast<int>(id))) ++seen;
    return seen;
  };
  const auto wave_deadline = SteadyClock::now() + std::chrono::seconds(w.timeout_s);
  while (started_seen(w.below) < w.expected && SteadyClock::now() < wave_deadline && !runtime::stop_requested()) {
    observer.poll(std::chrono::milliseconds(20));
    // The world may already be stepping (it waits for the recorder, not for us): a planned fault
    // at step k must fire at k, not once the last wave is seen. Live commands still wait for
    // the whole swarm: a pause of an agent that is still being discovered holds its discovery
    // up, and the run crawls.
    env_.injector().poll(observer, false);
    progress_.update(startup_progress(observer.poses().size(), static_cast<std::size_t>(plan_.agents), elapsed()));
  }
}

std::size_t RunSupervision::agents_alive() const {
  std::size_t n = 0;  // (a pack counts its agents)
  for (const std::string& s : alive_)
    if (s.rfind("agent-", 0) == 0)
      ++n;
    else if (s.rfind("pack-", 0) == 0)
      n += plan_.pack_size(s);
  return n;
}

// Supervise until the field service has ended the mission, or we are told to stop.
void RunSupervision::supervise() {
  Observer& observer = env_.observer();
  while (true) {
    observer.poll(std::chrono::milliseconds(50));
    env_.injector().poll(observer);
    const bool ended = poll_exits();
    if (runtime::stop_requested()) {
      interrupted_ = true;
      break;
    }
    if (ended) break;
    const std::size_t alive = agents_alive();
    if (alive == 0 && plan_.started_agents > 0 && observer.step() == 0 && !observer.stopped()) {
      // Every agent process died before the world's first step (a binary that does not start, a
      // bad flag): the world would wait out its start timeout for nobody.
      none_started_ = true;
      break;
    }
    progress_.update(progress_line(observer, referee_, plan_.sc,
                                   "agents " + std::to_string(alive) + "/" + std::to_string(plan_.agents), elapsed()));
  }
}

bool RunSupervision::poll_exits() {
  FaultInjector& injector = env_.injector();
  const auto& log = env_.log();
  for (auto& e : sup_.poll()) {
    if (env_.fault_pids()[e.name] == e.pid) alive_.erase(e.name);  // (not a restarted agent's old incarnation)
    exits_.push_back(e);
    if (e.name == "field_service") field_done_ = true;
    const bool clean = e.code == 0 && e.signal == 0;  // agents exit 0 only on the world's stop
    const bool injected = !clean && injector.caused(e);
    if (injected) log->info("{} (pid {}) {}: an injected fault", e.name, e.pid, e.describe());
    if (const ExitVerdict v = judge_exit(e, injected, plan_.sc); v.failure) {
      failures_.push_back(v.what);
      log->warn("{}; last lines of its log:\n{}", v.what, Supervisor::tail(logs_[e.name], 5));
      progress_.message("! " + v.what + "; last lines of " + logs_[e.name] + ":\n" +
                        Supervisor::tail(logs_[e.name], 5));
      if (v.abort) aborted_ = true;
    }
  }
  for (auto& e : recorder_sup_.poll()) {  // the record of the rest of the run is lost (verdict.hpp)
    recorder_exits_.push_back(e);
    if (!injector.caused(e)) {
      log->error("the recorder (pid {}) {}: the run is no longer recorded", e.pid, e.describe());
      progress_.message("! the recorder (pid " + std::to_string(e.pid) + ") " + e.describe() +
                        ": the run is no longer recorded; it will exit 1");
    }
  }
  return aborted_ || field_done_;
}

void RunSupervision::wind_down() {
  Observer& observer = env_.observer();
  FaultInjector& injector = env_.injector();
  if (observer.participant().ingress().rejected() > 0)
    injector.report_rejection_counts(runtime::rejection_summary(observer.participant().ingress()), observer.step());
  injector.finish();  // continue what a fault paused, so that it can stop
  // Let the agents finish on the world's stop; then make sure nothing is left.
  if (!interrupted_ && !aborted_ && !none_started_) {
    for (auto& e : sup_.wait_all(std::chrono::milliseconds(10000))) {
      exits_.push_back(e);
      if ((e.code != 0 || e.signal != 0) && !injector.caused(e))
        failures_.push_back(e.name + " (pid " + std::to_string(e.pid) + ") " + e.describe());
    }
  }
  for (auto& e : sup_.stop_all(std::chrono::milliseconds(3000))) exits_.push_back(e);
  for (int i = 0; i < 5; ++i) observer.poll(std::chrono::milliseconds(20));  // the last events
  progress_.update(
      progress_line(observer, referee_, plan_.sc,
                    final_agents_text(agent_ends(exits_, plan_), static_cast<std::size_t>(plan_.started_agents)),
                    elapsed()),
      true);
  progress_.done();
  // Everything that publishes has ended: the recorder drains, checks what it lost, and exits.
  for (auto& e : recorder_sup_.stop_all(std::chrono::milliseconds(15000))) recorder_exits_.push_back(e);
}

std::map<std::string, pid_t> RunSupervision::agent_pids() const {
  std::map<std::string, pid_t> out;
  for (int i = 0; i < plan_.agents; ++i) {
    const std::string name = "agent-" + std::to_string(i);
    if (const auto it = pids_.find(name); it != pids_.end())
      out[name] = it->second;
    else if (const auto f = env_.fault_pids().find(name); f != env_.fault_pids().end())
      out[name] = f->second;
  }
  return out;
}

}  // namespace swarm::launcher
