// swarm-coordinator: the group-formation service of one agent, as its own process. Runs one
// GroupMember (swarm_groups) for --id over DDS through GroupShell, for an agent whose own process
// cannot embed it (a robot running foreign code that publishes its swarm/pose): it reads every
// Pose and GroupMessage, publishes the protocol's messages and the group announcements, follows
// the world's step from swarm/clock, and ends on the world's stop or on Ctrl-C / SIGTERM.
// Protocol and wiring: docs/GROUP_FORMATION.md ("Over DDS").
#include <unistd.h>

#include <chrono>

#include "swarm/field/field.hpp"
#include "swarm/groups/group_shell.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"

int main(int argc, char** argv) {
  using namespace swarm;
  CLI::App app{
      "swarm-coordinator: the decentralised group-formation service for one agent, its own process.\n"
      "Use it beside an agent that publishes swarm/pose but does not run the protocol itself (e.g. a\n"
      "robot running foreign code). It answers requests for help, joins groups, keeps heartbeats and\n"
      "publishes the group announcements (swarm/group/state) on the agent's behalf.",
      "swarm-coordinator"};
  std::string scenario_path;
  unsigned id = 0;
  std::uint32_t incarnation = 0;
  std::optional<int> agents;
  std::optional<std::uint64_t> seed;
  std::string request_help;
  double lease_s = 0.5;
  runtime::ProcessFlags flags;
  app.add_option("--id", id, "the agent this service speaks for, 0..agents-1")->required();
  app.add_option("--scenario", scenario_path, "scenario YAML file (the field's dimension gives the observable minimum)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--agents", agents, "number of agents (overrides the scenario)")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed (overrides the scenario)");
  app.add_option("--incarnation", incarnation, "restart count of the agent (its Pose.incarnation)")
      ->capture_default_str();
  app.add_option(
         "--lease", lease_s,
         "group membership lease, seconds (of the world's steps, k * dt, when the scenario's clock is lock-step)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--request-help", request_help,
                 "STEP:NMIN: ask for a group of NMIN when the world's clock reaches STEP (scripted; fault runs)")
      ->check(groups::check_scripted_request);
  runtime::add_process_flags(app, flags);
  return runtime::run_process(app, argc, argv, [&](std::shared_ptr<spdlog::logger>& log) {
    std::optional<groups::ScriptedRequest> scripted;
    if (!request_help.empty()) scripted = groups::parse_scripted_request(request_help);
    const scenario::Scenario sc = scenario::load_scenario(scenario_path, agents, seed);
    const std::string name = "coordinator-" + std::to_string(id);
    const std::string uri = runtime::apply_process_flags(flags);
    log = runtime::setup_logging({name, flags.run_dir + "/" + name + ".log", flags.log_level, true});
    log->info("swarm-coordinator pid {} for agent {} scenario {} (DDS config {})", ::getpid(), id, sc.source_path, uri);

    groups::Config cfg;
    cfg.incarnation = incarnation;
    cfg.observable_min = field::make_field(sc.world.field)->dims() == 3 ? 4 : 3;
    cfg.lease_s = lease_s;
    // A lock-step world: the protocol's time is its step's, as in every swarm-agent of the run
    // (grants are compared across processes, so all must count in the same time).
    if (sc.clock.lockstep) cfg.step_s = sc.clock.dt;
    dds::ParticipantOptions po;
    po.identity = name;  // "coordinator-N": speaks for agent N on the group topics
    po.agents = static_cast<std::uint32_t>(sc.agents.count);
    po.max_steps = sc.stop.max_steps;
    dds::Participant participant(po);
    runtime::report_rejections(participant, log, {});  // logged; counted in the report below
    dds::Reader<msg::Clock> clock(participant);
    dds::WaitSet waitset(participant);
    groups::GroupShell shell(participant, static_cast<msg::AgentId>(id), cfg, log);
    shell.attach(waitset);
    waitset.attach(clock);
    runtime::set_stop_callback([&participant](int) { participant.interrupt(); });

    msg::Step step = 0;
    std::string reason = "stopped";
    int rc = runtime::kExitOk;
    bool requested = false;
    while (true) {
      if (runtime::stop_requested()) {
        rc = runtime::kExitInterrupted;
        reason = "interrupted";
        break;
      }
      waitset.wait(std::chrono::milliseconds(25));
      bool stop = false;
      for (auto& s : clock.take()) {
        if (!s.valid) continue;
        step = std::max(step, s.data.step);
        if (s.data.stop) {
          stop = true;
          reason = s.data.reason;
        }
      }
      const double now = runtime::wall_seconds();
      if (scripted && !requested && step >= scripted->step) {
        requested = true;
        shell.request_help(scripted->n_min, now, "scripted --request-help " + request_help);
      }
      shell.poll(now, step);
      if (stop) break;
    }
    const double now = runtime::wall_seconds();
    log->info("swarm-coordinator for agent {} ends at step {} ({})", id, step, reason);
    runtime::write_report(flags.run_dir, name,
                          {{"process", name},
                           {"agent", id},
                           {"pid", ::getpid()},
                           {"steps", step},
                           {"reason", reason},
                           {"topics", shell.topics_report()},
                           {"groups", shell.groups_report(now)},
                           {"rejected", runtime::rejections_json(participant.ingress().counts())}});
    return rc;
  });
}
