// swarm-recorder: the run's recorder, its own process. Subscribes to every swarm topic (the
// readings of every agent's partition too) and writes every sample into RUN_DIR/run.db (SQLite,
// WAL, batched transactions: a SIGKILL leaves the last committed batch readable). On SIGTERM or
// SIGINT it drains what is still arriving, checks what it stored against what each publisher
// reported, and writes RUN_DIR/recorder.report.json. Schema: docs/RECORDING.md.
#include <dds/version.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <type_traits>

#include "swarm/dds/topics.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"

namespace {
using namespace swarm;
using SteadyClock = std::chrono::steady_clock;

// A reader of topic M with the topic's QoS but KEEP_ALL history, so that a busy recorder never
// has a sample overwritten in its cache (the topics' KEEP_LAST depths are for their consumers).
template <typename M>
class TapReader {
 public:
  explicit TapReader(dds::Participant& p, const std::string& partition = {}) {
    auto [owned, r] = dds::detail::make_reader(p, p.topic(dds::Wire<M>::descriptor(p.naming()), dds::Topic<M>::name),
                                               dds::Topic<M>::qos(), partition, /*keep_all=*/true);
    owned_ = dds::Entity(owned);
    r_ = r;
    gate_ = dds::IngressGate<M, dds::Topic<M>>(p.ingress_ptr(), r_);
  }
  // The reader's entity, for the wait set (attach_matches).
  dds_entity_t get() const { return r_; }
  // Learns the identities of the writers matched now (drain does it too, when it has samples), so
  // that a writer that matched, wrote and left before the next drain keeps its identity.
  void resolve() { gate_.refresh(); }
  // Takes everything available into the database; returns the number of samples stored.
  std::size_t drain(recorder::RunDatabase& db) {
    std::size_t n = 0;
    for (;;) {
      buf_.clear();
      dds::check(dds::Wire<M>::take(r_, buf_, 256), dds::Topic<M>::name);
      if (buf_.empty()) break;
      const bool more = buf_.size() == 256;
      gate_.filter(buf_);  // phantom agents, forged rows, outsiders: counted, never stored
      const double now = runtime::wall_seconds();
      for (const auto& s : buf_)
        if (s.valid) {
          if constexpr (std::is_same_v<M, msg::PublisherReport>)
            db.add(s.data, now);
          else
            db.add(s.data, now, writer_of(s.publication));
          if constexpr (requires { s.data.agent_id; }) agents_.insert(s.data.agent_id);
          ++n;
        }
      if (!more) break;
    }
    received_ += n;
    return n;
  }
  std::uint64_t received() const { return received_; }
  // Who wrote through `publication`: the identity its writer announced (a swarm process's name,
  // dds::writer_identity), once per writer. Samples of writers that announced none are rejected
  // by the ingress check before they get here.
  const std::string& writer_of(dds_instance_handle_t publication) {
    auto it = writers_.find(publication);
    if (it == writers_.end()) it = writers_.emplace(publication, dds::writer_identity(r_, publication)).first;
    return it->second;
  }
  // The identities of the writers this reader has matched (whether or not they wrote yet).
  std::set<std::string> matched_identities() {
    std::set<std::string> out;
    dds_instance_handle_t hs[1024];
    const dds_return_t n = dds_get_matched_publications(r_, hs, 1024);
    for (dds_return_t i = 0; i < n && i < 1024; ++i) out.insert(writer_of(hs[i]));
    return out;
  }
  // The agents (agent_id) of the samples stored so far, for topics keyed by agent.
  const std::set<msg::AgentId>& agents() const { return agents_; }
  std::uint32_t matched_writers() const {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(r_, &st);
    return st.current_count;
  }

 private:
  dds::Entity owned_;
  dds_entity_t r_ = 0;
  std::vector<dds::Sample<M>> buf_;
  dds::IngressGate<M, dds::Topic<M>> gate_;
  std::map<dds_instance_handle_t, std::string> writers_;
  std::uint64_t received_ = 0;
  std::set<msg::AgentId> agents_;
};

// Faults a scenario plans (a top-level `faults:` list; docs/RECORDING.md, "Faults"), leniently:
// each item's step (`step` or `at_step`), kind (`kind`, `type` or `action`) and target
// (`target` or `agent`). Anything else is ignored.
void add_planned_faults(recorder::RunDatabase& db, const std::string& scenario_text, spdlog::logger& log) {
  try {
    const YAML::Node root = YAML::Load(scenario_text);
    const YAML::Node faults = root["faults"];
    if (!faults || !faults.IsSequence()) return;
    for (const auto& f : faults) {
      if (!f.IsMap()) continue;
      const auto first = [&](std::initializer_list<const char*> keys) -> YAML::Node {
        for (const char* k : keys)
          if (f[k]) return f[k];
        return YAML::Node();
      };
      const YAML::Node step = first({"step", "at_step"}), kind = first({"kind", "type", "action"}),
                       target = first({"target", "agent"});
      if (!kind) continue;
      std::ostringstream detail;
      detail << YAML::Dump(f);
      nlohmann::json d = {{"yaml", detail.str()}};
      // The target when it is one name; a missing key or a list (a partition's sides) is no
      // single target (not the string "null"), so any event of the kind matches.
      const std::string who = target && target.IsScalar() ? target.as<std::string>("") : "";
      db.add_planned_fault(step && step.IsScalar() ? step.as<std::uint64_t>(0) : 0, kind.as<std::string>(""), who,
                           d.dump());
    }
  } catch (const std::exception& e) {
    log.warn("could not read the scenario's faults list: {}", e.what());
  }
}

struct Options {
  std::string scenario_path;
  std::optional<std::uint64_t> seed;
  std::string command_line;
  std::string db_path;        // default RUN_DIR/run.db
  std::optional<int> agents;  // the run's agents (--agents), for the ingress checks
  double drain_quiet_s = 0.3;
  double drain_max_s = 5.0;
  // Measured (swarm-recorder-bench): a commit costs about as much as 1000 row inserts, so
  // batches of 100 ms keep 128 agents at 50 Hz at a small CPU share; a SIGKILL loses <= 100 ms.
  std::size_t batch_rows = 10000;
  int batch_ms = 100;
  // How often it takes what has arrived (and updates recorder.seen.json, which the world's
  // start-up gate reads): a gate waits at most this long more.
  int poll_ms = 10;
};

int record(const Options& o, const runtime::ProcessFlags& flags, const std::shared_ptr<spdlog::logger>& log) {
  const std::string db_path = o.db_path.empty() ? flags.run_dir + "/run.db" : o.db_path;
  const bool reopen = std::filesystem::exists(db_path);
  std::uint32_t agents = o.agents ? static_cast<std::uint32_t>(*o.agents) : 0;
  msg::Step max_steps = 0;
  if (!o.scenario_path.empty()) {
    try {
      const auto sc = scenario::load_scenario(o.scenario_path, o.agents, o.seed);
      agents = static_cast<std::uint32_t>(sc.agents.count);
      max_steps = sc.stop.max_steps;
    } catch (const std::exception&) {
      // (reported below, where the scenario is stored)
    }
  }
  recorder::RunDatabase db(db_path, reopen ? recorder::RunDatabase::Mode::Open : recorder::RunDatabase::Mode::Create,
                           {o.batch_rows, std::chrono::milliseconds(o.batch_ms)});
  if (reopen) {
    log->warn("{} exists: appending to it (a restarted recorder)", db_path);
  } else {
    recorder::RunInfo info;
    if (!o.scenario_path.empty()) {
      std::ifstream f(o.scenario_path);
      std::stringstream ss;
      ss << f.rdbuf();
      info.scenario_text = ss.str();
      info.scenario_name = std::filesystem::path(o.scenario_path).stem().string();
      try {
        const auto sc = scenario::load_scenario(o.scenario_path, std::nullopt, o.seed);
        info.scenario_name = sc.name;
        info.seed = sc.seed;
      } catch (const std::exception& e) {
        log->warn("scenario {}: {} (its text is stored as is)", o.scenario_path, e.what());
      }
    }
    if (o.seed) info.seed = *o.seed;
    info.command_line = o.command_line;
    info.swarm_version = SWARM_VERSION;
    info.dds_version = std::string("Cyclone DDS ") + DDS_VERSION;
    info.started_wall_s = runtime::wall_seconds();
    db.begin_run(info);
    add_planned_faults(db, info.scenario_text, *log);
    db.flush();
  }

  // (In secure mode its identity is whose credentials these are; it writes no samples itself.)
  dds::ParticipantOptions po;
  po.identity = "recorder";
  po.agents = agents;
  po.max_steps = max_steps;
  dds::Participant participant(po);
  // A rejected sample: a warning once per (writer, reason), and a `sample_rejected` event of the
  // recorder's own in run.db (swarm check counts them); the counts go into its report.
  std::uint64_t rejection_seq = 0;
  // The recorder's own events (it has no event writer): stored straight into run.db.
  const auto record_event = [&](const char* kind, const std::string& detail) {
    msg::Event e;
    e.source_id = wire::kRecorderSource;
    e.seq = ++rejection_seq;
    e.step = participant.ingress().with_context([](const wire::Context& c) { return c.step; });
    e.time_s = runtime::wall_seconds();
    e.component = "recorder";
    e.kind = kind;
    e.severity = 1;
    e.detail = detail;
    db.add(e, e.time_s, "recorder");
  };
  runtime::report_rejections(participant, log,
                             [&](const std::string& detail, msg::Step) { record_event("sample_rejected", detail); });
  // The recorder wakes on a period (poll_ms), a stop or a writer's match (resolve_all, below), never
  // on a sample: its readers keep all (TapReader), so a sample waits in the reader's cache until
  // the next drain and none is lost, and a run of thousands of samples a second does not wake the
  // recorder thousands of times (a wake-up per sample cost every step's critical path a share of
  // the machine's two cores).
  dds::WaitSet waitset(participant);  // (the participant's guard: a stop)
  TapReader<msg::Pose> poses(participant);
  TapReader<msg::Reading> readings(participant, dds::kAllAgentsPartition);
  TapReader<msg::Measurement> measurements(participant);
  TapReader<msg::Clock> clock(participant);
  TapReader<msg::GroupMessage> group_messages(participant);
  TapReader<msg::GroupState> group_states(participant);
  TapReader<msg::GroupEstimate> estimates(participant);
  TapReader<msg::SwitchRequest> switches(participant);
  TapReader<msg::Event> events(participant);
  TapReader<msg::TargetState> targets(participant);
  TapReader<msg::PublisherReport> reports(participant);
  runtime::set_stop_callback([&participant](int) { participant.interrupt(); });
  // The wait set wakes on a writer's match (not on its samples): see resolve().
  for (const dds_entity_t r :
       {poses.get(), readings.get(), measurements.get(), clock.get(), group_messages.get(), group_states.get(),
        estimates.get(), switches.get(), events.get(), targets.get(), reports.get()})
    waitset.attach_matches(r);
  const auto resolve_all = [&] {
    poses.resolve(), readings.resolve(), measurements.resolve(), clock.resolve(), group_messages.resolve();
    group_states.resolve(), estimates.resolve(), switches.resolve(), events.resolve(), targets.resolve();
    reports.resolve();
  };
  const auto drain_all = [&] {
    return poses.drain(db) + readings.drain(db) + measurements.drain(db) + clock.drain(db) + group_messages.drain(db) +
           group_states.drain(db) + estimates.drain(db) + switches.drain(db) + events.drain(db) + targets.drain(db) +
           reports.drain(db);
  };
  // Readers exist: tell the launcher it may start the world.
  { std::ofstream(flags.run_dir + "/recorder.ready") << ::getpid() << "\n"; }
  log->info("recording into {} (pid {})", db_path, ::getpid());

  // RUN_DIR/recorder.seen.json: the processes whose samples it has stored so far, those whose
  // poses and clock samples it has, the agents it has a reading for, and the processes whose
  // measurement and group-message writers it has matched (the volatile topics: a sample written
  // before that is lost), rewritten when one is added, so that a launcher (or the world) can hold back until the
  // recorder has matched them.
  std::size_t seen_count = 0, posed_count = 0, clocked_count = 0, readings_count = 0;
  std::set<std::string> measured, grouped;
  const auto write_seen = [&] {
    std::set<std::string> m = measurements.matched_identities(), g = group_messages.matched_identities();
    std::set<std::string> seen, posed, clocked;
    for (const auto& [key, n] : db.counts()) {
      seen.insert(key.second);
      if (key.first == "swarm/pose") posed.insert(key.second);
      if (key.first == "swarm/clock") clocked.insert(key.second);
    }
    if (seen.size() == seen_count && posed.size() == posed_count && clocked.size() == clocked_count &&
        readings.agents().size() == readings_count && m == measured && g == grouped)
      return;
    measured = std::move(m);
    grouped = std::move(g);
    seen_count = seen.size();
    posed_count = posed.size();
    clocked_count = clocked.size();
    readings_count = readings.agents().size();
    const nlohmann::json j = {{"pid", ::getpid()},
                              {"processes", seen},
                              {"poses_from", posed},
                              {"clock_from", clocked},
                              {"readings_for", readings.agents()},
                              {"measurement_writers_from", measured},
                              {"group_writers_from", grouped}};
    const std::string path = flags.run_dir + "/recorder.seen.json";
    std::ofstream(path + ".tmp") << j.dump() << "\n";
    std::filesystem::rename(path + ".tmp", path);
  };
  while (!runtime::stop_requested()) {
    waitset.wait(std::chrono::milliseconds(o.poll_ms));
    resolve_all();
    drain_all();
    write_seen();
    db.tick();
  }
  // Drain: keep taking until nothing arrived for drain_quiet_s (at most drain_max_s).
  log->info("stop requested (signal {}): draining; matched writers: {} pose, {} reading, {} event",
            runtime::stop_signal(), poses.matched_writers(), readings.matched_writers(), events.matched_writers());
  const auto t0 = SteadyClock::now();
  auto last_data = t0;
  while (std::chrono::duration<double>(SteadyClock::now() - t0).count() < o.drain_max_s &&
         std::chrono::duration<double>(SteadyClock::now() - last_data).count() < o.drain_quiet_s) {
    resolve_all();
    if (drain_all() > 0) last_data = SteadyClock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  db.flush();

  if (participant.ingress().rejected() > 0) {
    record_event("samples_rejected", runtime::dump_wire_json(runtime::rejection_summary(participant.ingress())));
    db.flush();
  }
  const auto completeness = db.check_completeness(recorder::read_report_files(flags.run_dir));
  const nlohmann::json comp = recorder::completeness_json(completeness);
  db.end_run(runtime::wall_seconds(), "stopped by signal " + std::to_string(runtime::stop_signal()));
  nlohmann::json by_writer = nlohmann::json::object();
  for (const auto& [key, n] : db.counts()) by_writer[key.first][key.second] = n;
  nlohmann::json rep = {
      {"process", "recorder"},
      {"pid", ::getpid()},
      {"database", db_path},
      {"rows", db.rows()},
      {"commits", db.commits()},
      {"rss_mb", runtime::rss_mb()},
      {"topics",
       {{"swarm/pose", {{"received", poses.received()}}},
        {"swarm/reading", {{"received", readings.received()}}},
        {"swarm/measurement", {{"received", measurements.received()}}},
        {"swarm/clock", {{"received", clock.received()}}},
        {"swarm/group/msg", {{"received", group_messages.received()}}},
        {"swarm/group/state", {{"received", group_states.received()}}},
        {"swarm/group/estimate", {{"received", estimates.received()}}},
        {"swarm/switch", {{"received", switches.received()}}},
        {"swarm/event", {{"received", events.received()}}},
        {"swarm/target", {{"received", targets.received()}}},
        {"swarm/report", {{"received", reports.received()}}}}},
      {"by_writer", by_writer},
      {"completeness", comp},
      {"rejected", runtime::rejections_json(participant.ingress().counts())},
  };
  runtime::write_report(flags.run_dir, "recorder", rep);
  if (comp["recorded_everything"].get<bool>())
    log->info("recorded everything: {} rows", db.rows());
  else
    for (const auto& m : comp["missing"]) log->warn("missing: {}", m.get<std::string>());
  std::filesystem::remove(flags.run_dir + "/recorder.ready");
  return runtime::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarm-recorder: records every sample of every swarm topic into RUN_DIR/run.db (SQLite), with the\n"
      "scenario text, seed, versions and command line. Stops on SIGTERM/SIGINT after draining, then checks\n"
      "what it stored against what each publisher reported (RUN_DIR/recorder.report.json). Started by\n"
      "`swarm run`; run it yourself to record a swarm started by hand. Schema: docs/RECORDING.md.",
      "swarm-recorder"};
  Options o;
  runtime::ProcessFlags flags;
  app.add_option("--scenario", o.scenario_path, "scenario YAML file (its text is stored in the database)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", o.seed, "the run's seed (overrides the scenario's)");
  app.add_option("--command-line", o.command_line, "the command line of the run, for the record");
  app.add_option("--db", o.db_path, "database file (default RUN_DIR/run.db; appended to if it exists)");
  app.add_option("--batch-rows", o.batch_rows, "commit after this many rows")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--batch-ms", o.batch_ms, "commit at least this often (ms)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--poll-ms", o.poll_ms, "take what has arrived this often (ms); it never wakes per sample")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--drain-quiet", o.drain_quiet_s, "on stop, drain until nothing arrived for this long (s)")
      ->capture_default_str();
  app.add_option("--agents", o.agents, "number of agents (overrides the scenario; bounds the agent ids it accepts)");
  runtime::add_process_flags(app, flags);
  return runtime::run_process(app, argc, argv, [&](std::shared_ptr<spdlog::logger>& log) {
    const std::string uri = runtime::apply_process_flags(flags);
    log = runtime::setup_logging({"recorder", flags.run_dir + "/recorder.log", flags.log_level, true});
    log->info("swarm-recorder pid {} (DDS config {})", ::getpid(), uri);
    return record(o, flags, log);
  });
}
