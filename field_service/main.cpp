// swarm-field-service: the world of a swarm run, its own process and the only holder of ground
// truth. Parses its flags and runs a FieldShell (swarm_field_shell): the world's pure driver
// (noisy, delayed readings, the lock-step clock, the referee) wired to DDS.
#include <unistd.h>

#include <optional>

#include "swarm/field/field_shell.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

using namespace swarm;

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
  app.add_option("--start-timeout", start_timeout,
                 "seconds to wait for every agent's first pose (the scenario's observers.timeout_s more when it "
                 "has observers)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--wait-for-recorder", recorder_wait,
                 "before the first step, wait up to this many seconds until the recorder has stored a pose of "
                 "every agent and matched its measurement and group-message writers (RUN_DIR/recorder.seen.json); "
                 "0 = no recorder (swarm run passes it)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  runtime::add_process_flags(app, flags);
  return runtime::run_process(app, argc, argv, [&](std::shared_ptr<spdlog::logger>& log) {
    scenario::Scenario sc = scenario::load_scenario(scenario_path, agents, seed);
    const std::string uri = runtime::apply_process_flags(flags);
    log = runtime::setup_logging({"field", flags.run_dir + "/field_service.log", flags.log_level, true});
    log->info("swarm-field-service pid {} scenario {} (DDS config {})", ::getpid(), sc.source_path, uri);
    field::FieldShell shell(std::move(sc), {start_timeout, flags.run_dir, recorder_wait}, log);
    return shell.run();
  });
}
