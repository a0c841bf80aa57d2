// `swarm run`: the plan (launch_plan.hpp), the environment (environment.hpp), the supervision
// (supervision.hpp) and the summary (summary.hpp), in that order.
#include "swarm/launcher/run.hpp"

#include <filesystem>
#include <fstream>

#include "environment.hpp"
#include "launch_plan.hpp"
#include "progress.hpp"
#include "summary.hpp"
#include "supervision.hpp"
#include "swarm/field/world.hpp"
#include "swarm/isolation/container.hpp"
#include "swarm/launcher/verdict.hpp"
#include "swarm/mission/referee.hpp"
#include "swarm/report/report.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::launcher {
namespace fs = std::filesystem;
using nlohmann::json;

RunOutcome run_scenario(const RunOptions& opts) {
  const LaunchPlan plan = checked_plan(opts);  // every refusal before anything starts
  if (opts.isolation == "container") {         // before the run folder: a refused run leaves nothing
    const std::string why =
        isolation::container_unavailable_reason(opts.image, runtime::share_path("deploy/podman/containers.conf"));
    if (!why.empty()) throw scenario::ScenarioError("swarm run", 0, "--isolation", "container: " + why);
  }
  const field::World world(plan.sc.world, plan.sc.seed);
  const mission::Referee referee(plan.sc.stop, world.field());

  Progress progress(opts.json ? stderr : stdout, !opts.quiet);
  RunEnvironment env(opts, plan, world, progress);
  RunSupervision supervision(opts, plan, env, progress, referee);
  supervision.run();

  const auto& log = env.log();
  json recorded = report::after_run(env.run_dir());
  Reports reports = read_reports(env.run_dir(), plan.agents);
  reports.recorded = std::move(recorded);
  Ending end;
  end.interrupted = supervision.interrupted();
  end.aborted = supervision.aborted();
  end.none_started = supervision.none_started();
  end.failures = supervision.failures();
  end.lost = recording_losses(
      supervision.recorder_exits(), [&](const ChildExit& e) { return env.injector().caused(e); }, reports.recorded);
  for (const auto& l : end.lost) log->error("lost: {}", l);
  end.pids = supervision.agent_pids();
  end.pack_of = env.pack_of();
  if (env.containers())
    for (int i = 0; i < plan.agents; ++i)
      end.containers["agent-" + std::to_string(i)] = env.containers()->current_container("agent-" + std::to_string(i));
  end.run_dir = env.run_dir();
  end.domain = env.domain();
  end.wall_time_s = supervision.elapsed();
  end.security = env.security_summary();
  RunOutcome out = build_summary(plan, referee, observed(env.observer()), reports, end);
  env.teardown(out.summary);
  {
    std::ofstream f(fs::path(env.run_dir()) / "summary.json");
    f << out.summary.dump(2, ' ', false, json::error_handler_t::replace) << '\n';
  }
  log->info("run ended: {} after {} steps", out.summary["reason"].get<std::string>(),
            out.summary["steps"].get<msg::Step>());
  log->flush();
  return out;
}

}  // namespace swarm::launcher
