// swarm sweep: one scenario over many seeds, in process (every core) or as real DDS runs. The
// sweep itself, its summary and its --out folder are sweep::run_sweep (sweep/sweep.hpp); this
// command parses the flags, checks what can be checked before any episode runs, draws the
// progress line and prints.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sweep/episodes.hpp"
#include "swarm/sweep/sweep.hpp"
#include "swarm/sweep/table.hpp"

namespace swarm::cli {
namespace {

struct SweepOptions {
  std::string scenario;
  std::uint64_t seeds = 50;
  std::uint64_t first_seed = 1;
  std::string mode = "inprocess";
  unsigned jobs = 0;
  std::optional<int> agents;
  bool json = false;
  bool quiet = false;
  bool episodes = false;
  std::string picture;   // missions: pictures of the first seed's episode into this folder
  std::string out;       // the per-episode table (CSV, JSON) and the distributions' pictures
  std::string runs_dir;  // --mode dds: the run folders' parent ("" = swarm run's default)
  ScenarioFlags flags;   // --set, --max-steps
};

// "[#####.....] 12/50 episodes, 3.1 s, ETA 9 s" on stderr, redrawn in place.
void draw_progress(std::size_t finished, std::size_t total, double elapsed_s, bool final) {
  const int width = 30;
  const int filled =
      static_cast<int>(static_cast<double>(width) * static_cast<double>(finished) / static_cast<double>(total));
  std::string eta;
  if (!final && finished > 0 && finished < total) {
    char b[48];
    std::snprintf(b, sizeof b, ", ETA %.0f s",
                  elapsed_s * static_cast<double>(total - finished) / static_cast<double>(finished));
    eta = b;
  }
  std::fprintf(stderr, "\r[%s%s] %zu/%zu episodes, %.1f s%s%s", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), finished, total, elapsed_s, eta.c_str(), final ? "\n" : "   ");
  std::fflush(stderr);
}

runtime::ExitCode sweep(const SweepOptions& o) {
  const std::string path = scenario::resolve_scenario(o.scenario, runtime::share_path("scenarios"));
  const sweep::Mode mode = o.mode == "dds" ? sweep::Mode::dds : sweep::Mode::inprocess;
  // (In process, --agents is not bounded by a DDS domain: no process, no participant.)
  const scenario::Scenario sc = scenario::load_scenario(
      path, o.agents, std::nullopt, o.flags.all(),
      mode == sweep::Mode::dds ? scenario::Deployment::Processes : scenario::Deployment::InProcess);
  const bool mission = scenario::is_mission(sc.strategy.type);
  if (!mission && !o.picture.empty()) {
    std::fprintf(stderr,
                 "error: --picture draws track_bearing and surface_curve missions; a %s run draws its "
                 "pictures with swarm run / swarm report\n",
                 to_string(sc.strategy.type));
    return runtime::kExitUsage;
  }
  if (mission && mode == sweep::Mode::dds && !o.picture.empty()) {
    std::fprintf(stderr,
                 "error: --picture draws an in-process episode; each --mode dds run draws its own pictures in "
                 "its run folder (swarm report)\n");
    return runtime::kExitUsage;
  }
  // Bad scenario parameters for the agent logic show here, before any episode runs.
  if (!mission)
    for (int id = 0; id < sc.agents.count; ++id) (void)agent::config_from_scenario(sc, static_cast<msg::AgentId>(id));
  if (!o.out.empty()) {
    if (const std::string why = sweep::prepare_out_dir(o.out); !why.empty()) {
      std::fprintf(stderr, "error: --out %s: %s\n", o.out.c_str(), why.c_str());
      return runtime::kExitUsage;
    }
  }
  sweep::SweepRequest r;
  r.path = path, r.seeds = o.seeds, r.first_seed = o.first_seed, r.mode = mode, r.jobs = o.jobs, r.agents = o.agents;
  r.runs_dir = o.runs_dir, r.sets = o.flags.all(), r.out = o.out, r.picture = o.picture;
  const bool bar = !o.quiet && ::isatty(STDERR_FILENO);
  double last_elapsed = 0.0;
  if (bar)
    r.progress = [&](std::size_t finished, std::size_t total, double elapsed_s) {
      last_elapsed = elapsed_s;
      // Every real run; in process every 256 episodes (thousands a minute).
      if (mode == sweep::Mode::dds || finished % 256 == 0 || finished == total)
        draw_progress(finished, total, elapsed_s, false);
    };
  sweep::SweepResult res;
  try {
    res = sweep::run_sweep(sc, r);
  } catch (const sweep::OutError& e) {
    std::fprintf(stderr, "error: --out %s: %s\n", o.out.c_str(), e.what());
    return runtime::kExitFailure;
  }
  if (bar) draw_progress(res.interrupted ? 0 : o.seeds, o.seeds, res.summary.value("elapsed_s", last_elapsed), true);
  if (res.interrupted) return runtime::kExitInterrupted;
  nlohmann::json j = res.summary;
  if (o.episodes && o.json) j["list"] = res.list;
  if (o.json)
    std::cout << j.dump(2) << std::endl;
  else
    std::cout << sweep::summary_text(j) << std::flush;
  return res.failed ? runtime::kExitFailure : runtime::kExitOk;
}

}  // namespace

void add_sweep(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run one scenario over many seeds and summarise: success rate, steps to the source (median, p90),\n"
      "the steps of the switches to cooperation and back, group sizes, and the speed of the sweep.\n"
      "In process (default) runs the same agent and protocol code as the processes, on an in-memory bus,\n"
      "on every core; --mode dds starts a real multi-process `swarm run` per seed (slow, one at a time).\n"
      "In lock-step both modes give the same trajectories for the same seed.\n\n"
      "  swarm sweep thesis-6.3.2-mu1.3 --seeds 1000\n"
      "  swarm sweep thesis-6.3.1-r20 --seeds 5 --mode dds --json\n"
      "  swarm sweep thesis-6.3.1-r10 --seeds 50 --out sweep-r10\n"
      "--out DIR writes DIR/episodes.csv (one row per episode), DIR/sweep.json (what --json --episodes prints)\n"
      "and histograms DIR/{steps_to_source,first_switch_to_cooperative,first_switch_back,group_sizes,\n"
      "final_distance}.png (and .pdf), the thesis's tolerance band shaded where it reports the figure.\n"
      "Missions track_bearing (Sec. 6.4) and surface_curve (Ch. VII) report their own figures, made the same\n"
      "way in both modes from what the agents published: group-target distance, estimate error and merge\n"
      "steps; level error and principal-direction error over the second half of each run.\n"
      "  swarm sweep thesis-6.4.5-four --seeds 20\n"
      "  swarm sweep thesis-6.4.5-switching --seeds 5 --mode dds\n"
      "  swarm sweep thesis-7.4-cylinder --seeds 20\n"
      "Exit code: 0 every episode ran (whatever it reached), 1 an episode failed to run or an --out file could not\n"
      "be written, 2 bad input (an --out folder that cannot be made or written: before any episode runs).");
  cmd->add_option("scenario", o->scenario, "a shipped scenario's name (swarm scenarios) or a YAML file")->required();
  cmd->add_option("--seeds", o->seeds, "number of episodes (seeds first-seed, first-seed+1, ...)")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  cmd->add_option("--first-seed", o->first_seed, "seed of the first episode")->capture_default_str();
  cmd->add_option("--mode", o->mode, "inprocess | dds")
      ->capture_default_str()
      ->check(CLI::IsMember({"inprocess", "dds"}));
  cmd->add_option("--runs-dir", o->runs_dir,
                  "--mode dds: put each run's folder here, as DIR/<scenario>-s<seed> (default: swarm run's, "
                  "runs/<scenario>-<date>-<time>-s<seed>)");
  cmd->add_option("--jobs", o->jobs, "threads for --mode inprocess (0: one per core)")->capture_default_str();
  cmd->add_option("--agents", o->agents,
                  "number of agents (overrides the scenario): up to 10000 in process, as many as `swarm run` takes "
                  "with --mode dds")
      ->check(whole_number(1, 100000));
  add_scenario_flags(*cmd, o->flags);
  cmd->add_flag("--json", o->json, "print one JSON object on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->add_flag("--episodes", o->episodes, "with --json: include every episode's result");
  cmd->add_option("--out", o->out,
                  "write into this folder (made if missing) the per-episode table as\n"
                  "episodes.csv (header, one row per episode, for pandas) and sweep.json (what --json --episodes\n"
                  "prints), and histograms (PNG and PDF) of steps to the source, first switch to cooperation and\n"
                  "back, group sizes and final distance (a mission: its own figures), with the thesis's figure\n"
                  "shaded where it reports one");
  cmd->add_option("--picture", o->picture,
                  "track_bearing, surface_curve: draw the first seed's episode into this folder (PNG)");
  cmd->callback([o, &exit_code] { exit_code = guarded([&] { return sweep(*o); }, o->json); });
}

}  // namespace swarm::cli
