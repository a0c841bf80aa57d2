#include "injector.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>

#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::launcher {
namespace fs = std::filesystem;
using faults::Kind;
using nlohmann::json;

namespace {
constexpr std::uint32_t kLauncherSourceId = wire::kLauncherSource;  // swarm/event source of the launcher
constexpr double kResolveTimeoutS = 30.0;                           // a group_* target that never appears: give up

bool is_transport(Kind k) { return k == Kind::Drop || k == Kind::Delay || k == Kind::Partition; }

void write_atomically(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
  }
  fs::rename(tmp, p);
}
}  // namespace

std::string pack_mode_refusal(const faults::Fault& f, bool packed) {
  if (!packed) return {};
  if (f.kind == Kind::Skew)
    return "skew needs one process per agent (a pack's agents share their process's clock); run without --agents-per-process";
  if (is_transport(f.kind) && f.layer != "network")
    return std::string(faults::to_string(f.kind)) +
           " in the transport layer needs one process per agent (a pack's agents "
           "share their process's fault rules); run without --agents-per-process";
  return {};
}
FaultInjector::FaultInjector(std::vector<faults::Fault> planned, int agents, std::uint64_t seed, std::string run_dir,
                             dds::Participant& participant, std::shared_ptr<spdlog::logger> log, Hooks hooks)
    : agents_(agents),
      seed_(seed),
      run_dir_(std::move(run_dir)),
      log_(std::move(log)),
      hooks_(std::move(hooks)),
      events_(participant),
      report_(participant),
      schedule_(planned) {
  fs::create_directories(fs::path(run_dir_) / "faults");
  if (hooks_.pack_of) fs::create_directories(fs::path(run_dir_) / "control" / "halt");
  fs::create_directories(fs::path(run_dir_) / "control");
  write_atomically(fs::path(run_dir_) / "control" / "launcher.json",
                   json{{"pid", ::getpid()}, {"agents", agents_}}.dump() + "\n");
  // Transport faults at a known step go into the files before anything starts: the processes
  // then apply them from exactly that step (the sample's own step), whatever the launcher sees.
  for (std::size_t i = 0; i < planned.size(); ++i) {
    const faults::Fault& f = planned[i];
    if (!is_transport(f.kind) || !f.at_step || !f.steps) continue;
    preinstalled_.insert(i);
    for (const auto& p : processes())
      for (auto& r : faults::rules_for(f, i, p, agents_, *f.at_step, 0.0)) files_[p].rules.push_back(r);
  }
  for (const auto& [p, pf] : files_) write_file(p);
  // The schedule runs on launcher time (follow-ups of faults fired before the world's step 1, a
  // pause's resume, must still come after their duration); `time_s` counts from step 1, so those
  // faults wait until it is seen.
  created_wall_ = runtime::wall_seconds();
  for (std::size_t i = 0; i < planned.size(); ++i)
    if (planned[i].at_time_s) {
      held_[i] = *planned[i].at_time_s;
      schedule_.set_time(i, std::numeric_limits<double>::infinity());
    }
  for (const auto& f : planned) log_->info("fault planned: {}", faults::describe(f));
}

FaultInjector::~FaultInjector() {
  std::error_code ec;
  fs::remove(fs::path(run_dir_) / "control" / "launcher.json", ec);
}

std::string FaultInjector::fault_file(const std::string& process) const {
  return (fs::path(run_dir_) / "faults" / (process + ".json")).string();
}

std::vector<std::string> FaultInjector::processes() const {
  std::vector<std::string> out = {faults::kFieldService};
  for (int i = 0; i < agents_; ++i) out.push_back("agent-" + std::to_string(i));
  return out;
}

void FaultInjector::write_file(const std::string& process) {
  faults::ProcessFaults& pf = files_[process];
  pf.seed = seed_;
  write_atomically(fault_file(process), faults::to_json(pf).dump(1) + "\n");
}

void FaultInjector::event(const std::string& kind, msg::Step step, json detail) {
  msg::Event e;
  e.source_id = kLauncherSourceId;
  e.seq = ++event_seq_;
  e.step = step;
  e.time_s = runtime::wall_seconds();
  e.component = "launcher";
  e.kind = kind;
  e.severity = kind == "fault_not_injected" ? 2 : 1;
  e.detail = detail.dump(-1, ' ', false, json::error_handler_t::replace);  // (it may hold wire strings)
  events_.write(e);
}

FaultInjector::Resolved FaultInjector::resolve(const std::string& target, const Observer& obs) const {
  if (target == faults::kGroupEstimator || target == faults::kGroupMember) {
    // The first live group (lowest id); its estimator is its lowest-id member (the leader,
    // docs/GROUP_FORMATION.md "Grants"), its "member" the highest-id other one.
    for (const auto& [id, g] : obs.groups()) {
      if (g.dissolved_step || g.members.size() < 2) continue;
      const auto [lo, hi] = std::minmax_element(g.members.begin(), g.members.end());
      return {"agent-" + std::to_string(target == faults::kGroupEstimator ? *lo : *hi), ""};
    }
    return {"", "no group has formed yet"};
  }
  return {target, ""};
}

void FaultInjector::poll(const Observer& obs, bool live_commands) {
  const double now = runtime::wall_seconds();
  if (!mission_start_wall_ && obs.step() >= 1) {
    mission_start_wall_ = now;
    for (const auto& [i, at] : held_) schedule_.set_time(i, now - created_wall_ + at);
    held_.clear();
  }
  const double t = mission_start_wall_ ? now - *mission_start_wall_ : -1.0;  // run time (events)
  if (live_commands) take_commands(obs);
  for (const auto& f : schedule_.due(obs.step(), now - created_wall_)) {
    waiting_since_.erase(f.index);
    fire(f, obs, t);
  }
  // Faults whose group target had not formed: try again.
  std::vector<faults::Firing> retry;
  for (const auto& [i, since] : waiting_since_) retry.push_back({i, schedule_.faults()[i], i});
  for (const auto& f : retry) fire(f, obs, t);
}

void FaultInjector::fire(const faults::Firing& firing, const Observer& obs, double t_s) {
  const faults::Fault& f = firing.fault;
  const msg::Step step = obs.step();
  const bool live = live_.count(firing.origin) > 0;
  faults::Fault shown = f;  // live faults and ends happen now: describe them at the step they fire
  if (live || f.follow_up) {
    shown.at_time_s.reset();
    shown.at_step = step;
  }
  json detail = {{"fault", faults::to_string(f.kind)},
                 {"index", firing.origin},
                 {"description", faults::describe(shown)},
                 {"origin", live ? "live" : "scenario"},
                 {"run_time_s", t_s}};
  // A planned firing by step (not a retry of one whose target had not resolved): the world waits
  // at this step for its event (faults::step_holds).
  if (!live && f.at_step && !waiting_since_.count(firing.index)) detail[faults::kHeldKey] = true;
  if (!f.target.empty()) detail["target"] = f.target;
  const auto finish_reply = [&](bool ok, const std::string& error) {
    auto it = live_replies_.find(firing.index);
    if (it == live_replies_.end()) return;
    faults::Fault now_f = f;  // a live fault fires now: describe it at the step it fired
    now_f.at_step = step;
    json r = {{"ok", ok}, {"step", step}, {"fault", faults::to_json(now_f)}, {"description", faults::describe(now_f)}};
    if (!ok) r["error"] = error;
    if (detail.contains("process")) r["process"] = detail["process"];
    reply(it->second, r);
    live_replies_.erase(it);
  };

  // The fault could not be injected: say why, drop its follow-up, answer its command.
  const auto not_injected = [&](const std::string& why) {
    json d = detail;
    d["fault"] = "none";
    d["planned"] = faults::to_string(f.kind);
    d["reason"] = why;
    event("fault_not_injected", step, d);
    log_->warn("fault not injected: {}: {}", faults::describe(f), why);
    if (const auto follow_up = schedule_.follow_up_of(firing.index)) schedule_.cancel(*follow_up);
    finish_reply(false, why);
  };

  if (f.follow_up) {
    // The end of something that lasts.
    const std::string process = resolved_.count(firing.origin) ? resolved_[firing.origin] : std::string();
    json d = detail;
    d["of"] = faults::to_string(f.kind);
    if (!process.empty()) d["process"] = process;
    switch (f.kind) {
      case Kind::Resume: {
        d["fault"] = "resume";
        if (pack_of(process))
          halt(process, "run");
        else if (const auto pid = hooks_.pid_of(process))
          (void)send(process, *pid, SIGCONT);
        paused_.erase(process);
        log_->info("fault ended: {} resumed", process);
        break;
      }
      case Kind::Restart: {
        d["fault"] = "start";
        const std::uint32_t inc = ++incarnation_[process];
        const pid_t pid = hooks_.start_again(process, inc);
        d["pid"] = pid;
        d["incarnation"] = inc;
        log_->info("fault: {} started again (incarnation {}, pid {})", process, inc, pid);
        break;
      }
      default:
        d["fault"] = "window_end";
        try {
          if (f.kind == Kind::Partition && f.layer == "network" && network_cut_.erase(firing.origin) &&
              hooks_.heal_network) {
            d["layer"] = "network";
            d["dropped_packets"] = hooks_.heal_network();
          }
          if (const auto it = network_drops_.find(firing.origin); f.kind == Kind::Drop && it != network_drops_.end()) {
            d["layer"] = "network";
            d["process"] = f.target;
            const int handle = it->second;
            network_drops_.erase(it);
            d["dropped_packets"] = hooks_.remove_drop_network(f.target, handle);
          }
        } catch (const std::exception& e) {  // nft failed: say so; the namespaces go at the end anyway
          d["error"] = std::string("nft: ") + e.what();
          log_->warn("fault window end: {}: nft: {}", faults::describe(f), e.what());
        }
        log_->info("fault window ended: {}", faults::describe(f));
        break;
    }
    event("fault_ended", step, d);
    return;
  }

  switch (f.kind) {
    case Kind::Kill:
    case Kind::KillProcess:
    case Kind::Pause:
    case Kind::Resume:
    case Kind::Restart:
    case Kind::Skew: {
      const Resolved r = resolve(f.target, obs);
      // A pause's resume / a restart's new start counts from when the signal is really sent.
      const auto follow_up = schedule_.follow_up_of(firing.index);
      if (r.process.empty()) {
        // A role that does not exist yet: wait for it (a group forms), up to a limit.
        const double now = runtime::wall_seconds();
        auto [it, inserted] = waiting_since_.emplace(firing.index, now);
        if (inserted &&
            detail.contains(
                faults::kHeldKey)) {  // the world's hold ends; it goes on (a group forms) while the fault waits
          json d = detail;
          d["reason"] = r.why;
          d["waits_s"] = kResolveTimeoutS;
          event("fault_waiting", step, d);
        }
        if (follow_up) schedule_.set_time(*follow_up, std::numeric_limits<double>::infinity());
        if (now - it->second < kResolveTimeoutS) return;
        waiting_since_.erase(it);
        if (follow_up) schedule_.cancel(*follow_up);
        json d = detail;
        d["fault"] = "none";
        d["planned"] = faults::to_string(f.kind);
        d["reason"] = r.why;
        event("fault_not_injected", step, d);
        log_->warn("fault not injected: {}: {}", faults::describe(f), r.why);
        finish_reply(false, r.why);
        return;
      }
      if (waiting_since_.erase(firing.index) && follow_up)
        schedule_.set_time(
            *follow_up, runtime::wall_seconds() - created_wall_ + (f.kind == Kind::Restart ? f.after_s : f.duration_s));
      resolved_[firing.index] = r.process;
      detail["process"] = r.process;
      if (f.kind == Kind::Skew) {
        files_[r.process].clock_offset_s = f.offset_s;
        write_file(r.process);
        detail["offset_s"] = f.offset_s;
        break;
      }
      // Pack mode: the process is the agent's pack; kill-process kills it, every agent in it.
      const std::optional<std::string> pack = pack_of(r.process);
      const std::string process = f.kind == Kind::KillProcess && pack ? *pack : r.process;
      if (pack) detail["pack"] = *pack;
      if (f.kind == Kind::KillProcess) detail["killed_process"] = process;
      const auto pid = hooks_.pid_of(process);
      if (!pid) return not_injected(r.process + " is not running");
      detail["pid"] = *pid;
      if (hooks_.container_of) detail["container"] = hooks_.container_of(process);
      std::string failed;
      if (pack && f.kind != Kind::KillProcess) {
        // One agent of a pack: its logic stops (or waits), its neighbours go on.
        const bool stop = f.kind == Kind::Kill || f.kind == Kind::Restart;
        halt(r.process, stop ? "kill" : f.kind == Kind::Pause ? "pause" : "run");
        if (f.kind == Kind::Pause) {
          paused_.insert(r.process);
          detail["duration_s"] = f.duration_s;
        } else {
          paused_.erase(r.process);
        }
      } else if (f.kind == Kind::Kill || f.kind == Kind::KillProcess || f.kind == Kind::Restart) {
        killed_.insert({process, *pid});
        failed = send(process, *pid, SIGKILL);
      } else if (f.kind == Kind::Pause) {
        failed = send(process, *pid, SIGSTOP);
        if (failed.empty()) paused_.insert(r.process);
        detail["duration_s"] = f.duration_s;
      } else {
        failed = send(process, *pid, SIGCONT);
        paused_.erase(r.process);
      }
      if (!failed.empty()) {  // (a container's podman command failed: the fault did not happen)
        killed_.erase({process, *pid});
        return not_injected(failed);
      }
      break;
    }
    case Kind::Drop:
    case Kind::Delay:
    case Kind::Partition: {
      if (f.layer == "network") {
        // nft in the namespaces: from now, for every packet (not only the cooperation topics).
        if (!hooks_.partition_network)
          return not_injected("a network-layer fault needs swarm run --isolation netns or container");
        detail["layer"] = "network";
        detail["from_step"] = step;
        try {
          if (f.kind == Kind::Drop) {
            network_drops_[firing.index] = hooks_.drop_network(f.target, f.fraction);
            detail["process"] = f.target;
            detail["fraction"] = f.fraction;
            break;
          }
          std::vector<std::string> a, b;
          for (int i = 0; i < agents_; ++i)
            (std::find(f.agents.begin(), f.agents.end(), static_cast<msg::AgentId>(i)) != f.agents.end() ? a : b)
                .push_back("agent-" + std::to_string(i));
          hooks_.partition_network(a, b);
          network_cut_.insert(firing.index);
        } catch (const std::exception& e) {  // nft failed: the run goes on without this fault
          network_cut_.erase(firing.index);
          return not_injected(std::string("nft: ") + e.what());
        }
        detail["agents"] = f.agents;
        break;
      }
      if (!preinstalled_.count(firing.index)) {
        // Live or time-based: from the next step (or now) on.
        for (const auto& p : processes()) {
          const auto rules = faults::rules_for(f, firing.index, p, agents_, step + 1, runtime::wall_seconds());
          if (rules.empty()) continue;
          for (const auto& r : rules) files_[p].rules.push_back(r);
          write_file(p);
        }
        detail["from_step"] = step + 1;
      } else {
        detail["from_step"] = *f.at_step;
      }
      if (f.kind == Kind::Partition)
        detail["agents"] = f.agents;
      else
        detail["topic"] = f.topic;
      break;
    }
  }
  log_->info("fault injected at step {}: {}{}", step, faults::describe(f),
             detail.contains("process") ? " -> " + detail["process"].get<std::string>() : "");
  fired_.push_back(detail);
  event("fault_injected", step, detail);
  finish_reply(true, "");
}

void FaultInjector::take_commands(const Observer& obs) {
  const fs::path dir = fs::path(run_dir_) / "control";
  std::error_code ec;
  std::vector<fs::path> cmds;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("cmd-", 0) == 0 && e.path().extension() == ".json") cmds.push_back(e.path());
  }
  std::sort(cmds.begin(), cmds.end());
  for (const auto& p : cmds) {
    std::ifstream in(p);
    const json j = json::parse(in, nullptr, false);
    in.close();
    fs::remove(p, ec);
    const std::string reply_path = j.is_object() && j.contains("reply") && j["reply"].is_string()
                                       ? j["reply"].get<std::string>()
                                       : (dir / ("reply-" + p.stem().string() + ".json")).string();
    try {
      if (!j.is_object() || !j.contains("fault")) throw std::invalid_argument("a command is {\"fault\": {...}}");
      faults::Fault f = faults::fault_from_json(j["fault"]);
      f.at_time_s.reset();
      f.at_step = 0;  // live: now
      if (const auto e = faults::validate(f, agents_))
        throw std::invalid_argument((e->key.empty() ? "" : e->key + ": ") + e->message);
      if (const std::string why = pack_mode_refusal(f, hooks_.pack_of != nullptr); !why.empty())
        throw std::invalid_argument(why);
      const std::size_t i = schedule_.add(f);
      live_replies_[i] = reply_path;
      live_.insert(i);
      log_->info("live fault command: {}", faults::describe(f));
    } catch (const std::exception& e) {
      reply(reply_path, {{"ok", false}, {"error", e.what()}, {"step", obs.step()}});
    }
  }
}

void FaultInjector::reply(const std::string& reply_path, const json& j) {
  std::error_code ec;
  try {
    write_atomically(reply_path, j.dump(2) + "\n");
  } catch (const std::exception& e) {
    log_->warn("cannot answer a fault command at {}: {}", reply_path, e.what());
  }
}

void FaultInjector::halt(const std::string& agent, const char* what) {
  write_atomically(runtime::halt_file(run_dir_, agent), std::string(what) + "\n");
}

std::string FaultInjector::send(const std::string& process, pid_t pid, int sig) {
  if (hooks_.signal_process) return hooks_.signal_process(process, sig);
  (void)::kill(pid, sig);  // (a process that has just ended: its exit is seen as usual)
  return {};
}

bool FaultInjector::caused(const ChildExit& e) const { return killed_.count({e.name, e.pid}) > 0; }

void FaultInjector::finish() {
  for (const auto& p : paused_)
    if (pack_of(p))
      halt(p, "run");
    else if (const auto pid = hooks_.pid_of(p))
      (void)send(p, *pid, SIGCONT);
  paused_.clear();
  for (const auto& [i, path] : live_replies_)
    reply(path, {{"ok", false}, {"error", "the run ended before the fault fired"}});
  live_replies_.clear();
  msg::PublisherReport pr;
  pr.process = "launcher";  // the writer name the recorder gives component "launcher"
  pr.pid = static_cast<std::uint32_t>(::getpid());
  pr.counts = {{"swarm/event", events_.written(), 0, 0}};
  report_.write(pr);
}

}  // namespace swarm::launcher
