// swarm sweep: one scenario over many seeds, in process (both cores) or as real DDS runs.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/report/distribution.hpp"
#include "swarm/report/mission.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sweep/episodes.hpp"
#include "swarm/sweep/table.hpp"
#include "swarm/thesis/reference.hpp"

namespace swarm::cli {
namespace {

using sweep::dist;
using sweep::EpisodeSummary;
using sweep::MissionSummary;

// True (and counted in `failed`, the first five kept in `errors`) if episode `r` did not run.
template <class Result>
bool did_not_run(const Result& r, std::size_t& failed, std::vector<std::string>& errors) {
  if (r.error.empty()) return false;
  ++failed;
  if (errors.size() < 5) errors.push_back("seed " + std::to_string(r.seed) + ": " + r.error);
  return true;
}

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
  std::string picture;  // missions: pictures of the first seed's episode into this folder
  std::string out;      // the per-episode table (CSV, JSON) and the distributions' pictures
  std::string runs_dir;  // --mode dds: the run folders' parent ("" = swarm run's default)
  ScenarioFlags flags;  // --set, --max-steps
};

// The thesis's figure for `metric` of the scenario's experiment, when it has one (Sec. 6.3's
// reference results, thesis/reference.hpp).
std::optional<report::ThesisMark> thesis_mark(const std::string& scenario, thesis::Metric metric, const char* prefix = "") {
  const thesis::Experiment* e = thesis::by_scenario(scenario);
  if (!e) return std::nullopt;
  for (const auto& c : e->checks)
    if (c.metric == metric && c.source == thesis::Source::Sweep && std::isfinite(c.lo) && std::isfinite(c.hi))
      return report::ThesisMark{c.lo, c.hi, prefix + c.thesis};
  return std::nullopt;
}

// --out DIR of a mission sweep: DIR/episodes.csv, DIR/sweep.json and the histograms of its
// figures (target 0's for track_bearing). Throws std::runtime_error naming a file not written.
std::vector<std::string> write_mission_out(const std::string& dir, const std::string& scenario, bool track,
                                           const std::vector<MissionSummary>& results, const nlohmann::json& j) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  const auto at = [&](const char* name) { return (fs::path(dir) / name).string(); };
  sweep::write_text(at("episodes.csv"), sweep::missions_csv(results, track));
  files.push_back(at("episodes.csv"));
  sweep::write_text(at("sweep.json"), j.dump(2) + "\n");
  files.push_back(at("sweep.json"));
  using thesis::Metric;
  std::vector<double> a, b, c;
  for (const auto& r : results) {
    if (!r.error.empty()) continue;
    if (track) {
      a.push_back(r.final_distance), b.push_back(r.estimate_error);
      if (!r.merge_steps.empty()) c.push_back(static_cast<double>(r.merge_steps.front()));
    } else {
      a.push_back(r.level_error), b.push_back(r.direction_error), c.push_back(r.within20);
    }
  }
  const std::size_t ran = a.size();
  const auto picture = [&](const char* name, const std::string& what, const char* xlabel, std::vector<double> v,
                           Metric metric, bool integer) {
    report::Distribution d;
    d.name = name, d.title = scenario + ": " + what, d.xlabel = xlabel, d.values = std::move(v);
    d.integer = integer, d.of = ran, d.thesis = thesis_mark(scenario, metric);
    return d;
  };
  const std::vector<report::Distribution> pictures =
      track ? std::vector<report::Distribution>{
                  picture("final_distance", "final group-target distance", "distance", a, Metric::FinalDistance, false),
                  picture("estimate_error", "estimate error (second half)", "distance", b, Metric::EstimateError, false),
                  picture("first_merge_step", "first merge", "step", c, Metric::FirstMergeStep, true)}
            : std::vector<report::Distribution>{
                  picture("level_error", "median |z(r_c) - C| (second half)", "level error", a, Metric::LevelError, false),
                  picture("direction_error", "median |direction error| (second half)", "degrees", b,
                          Metric::DirectionErrorDeg, false),
                  picture("within_20deg", "fraction of steps within +-20 deg (second half)", "fraction", c,
                          Metric::WithinTwentyDeg, false)};
  for (const auto& d : pictures)
    for (auto& f : report::distribution_picture(d, dir)) files.push_back(std::move(f));
  return files;
}

// The sweep of a mission: in-process episodes on every core, or (track_bearing) one `swarm run`
// per seed; figures per episode, one summary.
runtime::ExitCode sweep_mission(const scenario::Scenario& sc, const std::string& path, const SweepOptions& o) {
  const bool track = sc.strategy.type == "track_bearing";
  const bool dds = o.mode == "dds";
  if (dds && !o.picture.empty()) {
    std::fprintf(stderr, "error: --picture draws an in-process episode; each --mode dds run draws its own pictures in "
                         "its run folder (swarm report)\n");
    return runtime::kExitUsage;
  }
  if (!o.out.empty()) {
    if (const std::string why = sweep::prepare_out_dir(o.out); !why.empty()) {
      std::fprintf(stderr, "error: --out %s: %s\n", o.out.c_str(), why.c_str());
      return runtime::kExitUsage;
    }
  }
  const std::size_t n = o.seeds;
  std::vector<MissionSummary> results(n);
  std::atomic<std::size_t> next{0};
  const unsigned jobs = dds ? 1u : (o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency()));
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || runtime::stop_requested()) return;
      results[i] = dds ? sweep::run_mission_dds({path, sc.name, o.first_seed + i, o.agents, o.runs_dir, o.flags.all()}, track)
                       : sweep::run_mission(sc, o.first_seed + i);
      if (dds && !o.quiet && !o.json)
        std::fprintf(stderr, "%sswarm run %zu/%zu done", ::isatty(STDERR_FILENO) ? "\r" : (i ? "\n" : ""), i + 1, n),
            std::fflush(stderr);
    }
  };
  sweep::run_on_threads(jobs, worker);
  if (dds && !o.quiet && !o.json) std::fputc('\n', stderr);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (runtime::stop_requested()) return runtime::kExitInterrupted;

  std::vector<double> fd, ee, fee, merge, merged, lev, maxlev, dir, within;
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> per_target;  // final distance, estimate error
  std::size_t failed = 0;
  std::vector<std::string> errors;
  for (const auto& r : results) {
    if (did_not_run(r, failed, errors)) continue;
    if (track) {
      fd.push_back(r.final_distance);
      ee.push_back(r.estimate_error);
      fee.push_back(r.final_estimate_error);
      merged.push_back(r.merge_steps.empty() ? 0.0 : 1.0);
      if (!r.merge_steps.empty()) merge.push_back(static_cast<double>(r.merge_steps.front()));
      for (const auto& t : r.targets) {
        per_target[t.target].first.push_back(t.final_distance);
        per_target[t.target].second.push_back(t.estimate_error);
      }
    } else {
      lev.push_back(r.level_error);
      maxlev.push_back(r.max_level_error);
      dir.push_back(r.direction_error);
      within.push_back(r.within20);
    }
  }
  nlohmann::json j = {{"scenario", sc.name}, {"mode", o.mode},        {"mission", sc.strategy.type},
                      {"episodes", n},       {"first_seed", o.first_seed}, {"failed", failed},
                      {"errors", errors}};
  if (track) {
    j["final_distance"] = dist(fd);
    j["estimate_error"] = dist(ee);
    j["final_estimate_error"] = dist(fee);
    j["merged"] = static_cast<std::size_t>(std::count(merged.begin(), merged.end(), 1.0));
    j["first_merge_step"] = dist(merge);
    if (per_target.size() > 1) {  // the figures above are target 0's
      nlohmann::json a = nlohmann::json::array();
      for (const auto& [t, v] : per_target)
        a.push_back({{"target", t}, {"final_distance", dist(v.first)}, {"estimate_error", dist(v.second)}});
      j["targets"] = a;
    }
  } else {
    j["settle_steps"] = "second half of each run";
    j["level"] = sc.strategy.surface.level;
    j["level_error"] = dist(lev);
    j["max_level_error"] = dist(maxlev);
    j["direction_error_deg"] = dist(dir);
    j["fraction_within_20deg"] = dist(within);
  }
  if (!o.picture.empty()) {
    // The first seed's episode again (deterministic: the same one the figures above counted).
    scenario::Scenario s1 = sc;
    s1.seed = o.first_seed;
    const std::string title = sc.name + " seed " + std::to_string(o.first_seed);
    const sweep::MissionEpisodes e = sweep::mission_episodes(s1);
    std::vector<std::string> files;
    if (e.track) files = report::tracking_pictures(*e.track, o.picture, title);
    else if (e.surface) files = report::surface_pictures(*e.surface, s1, o.picture, title);
    j["pictures"] = files;
  }
  j["elapsed_s"] = elapsed;
  j["jobs"] = jobs;
  j["episodes_per_min"] = elapsed > 0 ? 60.0 * static_cast<double>(n) / elapsed : 0.0;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : results) list.push_back(sweep::mission_episode_json(r, track));
  std::vector<std::string> written;
  if (!o.out.empty()) {
    nlohmann::json full = j;
    full["list"] = list;
    try {
      written = write_mission_out(o.out, sc.name, track, results, full);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --out %s: %s\n", o.out.c_str(), e.what());
      return runtime::kExitFailure;
    }
    j["files"] = written;
  }
  if (o.episodes && o.json) j["list"] = list;
  if (o.json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    const auto fmt = [](const nlohmann::json& d, const char* unit) {
      if (d["n"] == 0) return std::string("-");
      char b[160];
      std::snprintf(b, sizeof b, "median %.3g%s, p90 %.3g%s (%d episodes)", d["median"].get<double>(), unit,
                    d["p90"].get<double>(), unit, d["n"].get<int>());
      return std::string(b);
    };
    const std::size_t ran = n - failed;
    std::printf("%s: %zu/%zu episodes ran, %s mission, %s mode, %u jobs\n", sc.name.c_str(), ran, n,
                sc.strategy.type.c_str(), o.mode.c_str(), jobs);
    if (track) {
      std::printf("  final group-target distance: %s\n", fmt(j["final_distance"], "").c_str());
      std::printf("  estimate error (2nd half):   %s\n", fmt(j["estimate_error"], "").c_str());
      std::printf("  final estimate error:        %s\n", fmt(j["final_estimate_error"], "").c_str());
      std::printf("  merged:                      %zu/%zu episodes; first merge step %s\n", j["merged"].get<std::size_t>(),
                  ran, fmt(j["first_merge_step"], "").c_str());
      if (j.contains("targets")) {
        std::printf("  (the figures above are target 0's)\n");
        for (const auto& t : j["targets"])
          std::printf("  target %d: final distance %s; estimate error %s\n", t["target"].get<int>(),
                      fmt(t["final_distance"], "").c_str(), fmt(t["estimate_error"], "").c_str());
      }
    } else {
      std::printf("  second half, |z(r_c) - C| (C = %g): %s\n", sc.strategy.surface.level, fmt(j["level_error"], "").c_str());
      std::printf("  max |z(r_c) - C|:            %s\n", fmt(j["max_level_error"], "").c_str());
      std::printf("  |direction error|:           %s\n", fmt(j["direction_error_deg"], " deg").c_str());
      std::printf("  fraction within +-20 deg:    %s\n", fmt(j["fraction_within_20deg"], "").c_str());
    }
    std::printf("  %.2f s, %.0f episodes/min\n", elapsed, j["episodes_per_min"].get<double>());
    for (const auto& e : errors) std::printf("  failed: %s\n", e.c_str());
    if (j.contains("pictures"))
      for (const auto& f : j["pictures"]) std::printf("  picture: %s\n", f.get<std::string>().c_str());
    for (const auto& f : written) std::printf("  wrote: %s\n", f.c_str());
  }
  return failed ? runtime::kExitFailure : runtime::kExitOk;
}

// --out DIR of a source-seeking sweep: DIR/episodes.csv, DIR/sweep.json (`j`, the object
// `--json --episodes` prints) and a histogram of each figure. Returns the files written; throws
// std::runtime_error naming a file that could not be written.
std::vector<std::string> write_sweep_out(const std::string& dir, const std::string& scenario,
                                         const std::vector<EpisodeSummary>& results, const nlohmann::json& j) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  const auto at = [&](const char* name) { return (fs::path(dir) / name).string(); };
  sweep::write_text(at("episodes.csv"), sweep::episodes_csv(results));
  files.push_back(at("episodes.csv"));
  sweep::write_text(at("sweep.json"), j.dump(2) + "\n");
  files.push_back(at("sweep.json"));
  std::vector<double> steps, coop, back, groups, dist_end;
  for (const auto& r : results) {
    if (!r.error.empty()) continue;
    if (r.converged) steps.push_back(static_cast<double>(r.steps));
    if (!r.to_cooperative.empty()) coop.push_back(static_cast<double>(r.to_cooperative.front()));
    if (!r.to_individual.empty()) back.push_back(static_cast<double>(r.to_individual.front()));
    for (auto g : r.group_sizes) groups.push_back(static_cast<double>(g));
    dist_end.push_back(r.final_distance);
  }
  using thesis::Metric;
  const std::size_t ran = dist_end.size();
  // Out of the episodes that ran (the groups are counted on their own).
  const auto picture = [&](const char* name, const std::string& what, const char* xlabel, std::vector<double> v,
                           std::optional<report::ThesisMark> mark, bool integer = true, const char* counted = "episodes",
                           std::size_t of = 0) {
    report::Distribution d;
    d.name = name, d.title = scenario + ": " + what, d.xlabel = xlabel, d.values = std::move(v);
    d.integer = integer, d.counted = counted, d.of = of;
    d.thesis = std::move(mark);
    return d;
  };
  const std::vector<report::Distribution> pictures = {
      picture("steps_to_source", "steps to the source (episodes that reached it)", "steps", steps,
              thesis_mark(scenario, Metric::StepsToSource), true, "episodes", ran),
      picture("first_switch_to_cooperative", "first switch to cooperation", "step", coop,
              thesis_mark(scenario, Metric::FirstCooperation), true, "episodes", ran),
      picture("first_switch_back", "first switch back to individual", "step", back,
              thesis_mark(scenario, Metric::FirstBackSwitch), true, "episodes", ran),
      picture("group_sizes", "size of each committed group", "agents", groups,
              thesis_mark(scenario, Metric::FirstGroupSize, "first group: "), true, "groups"),
      picture("final_distance", "final distance to the source", "distance", dist_end, std::nullopt, false, "episodes", ran),
  };
  for (const auto& d : pictures)
    for (auto& f : report::distribution_picture(d, dir)) files.push_back(std::move(f));
  return files;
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
  cmd->add_option("--mode", o->mode, "inprocess | dds")->capture_default_str()->check(CLI::IsMember({"inprocess", "dds"}));
  cmd->add_option("--runs-dir", o->runs_dir,
                  "--mode dds: put each run's folder here, as DIR/<scenario>-s<seed> (default: swarm run's, "
                  "runs/<scenario>-<date>-<time>-s<seed>)");
  cmd->add_option("--jobs", o->jobs, "threads for --mode inprocess (0: one per core)")->capture_default_str();
  cmd->add_option("--agents", o->agents, "number of agents (overrides the scenario)")->check(whole_number(1, 100000));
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
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      const std::string path = scenario::resolve_scenario(o->scenario, runtime::share_path("scenarios"));
      scenario::Scenario sc = runtime::load_scenario(path, o->agents, std::nullopt, o->flags.all());
      if (sweep::is_mission(sc.strategy.type)) return sweep_mission(sc, path, *o);
      if (!o->picture.empty()) {
        std::fprintf(stderr, "error: --picture draws track_bearing and surface_curve missions; a %s run draws its "
                             "pictures with swarm run / swarm report\n", sc.strategy.type.c_str());
        return runtime::kExitUsage;
      }
      // Bad scenario parameters for the agent logic show here, before any episode runs.
      for (int id = 0; id < sc.agents.count; ++id) (void)agent::config_from_scenario(sc, static_cast<msg::AgentId>(id));
      if (!o->out.empty()) {
        if (const std::string why = sweep::prepare_out_dir(o->out); !why.empty()) {
          std::fprintf(stderr, "error: --out %s: %s\n", o->out.c_str(), why.c_str());
          return runtime::kExitUsage;
        }
      }
      const std::size_t n = o->seeds;
      std::vector<EpisodeSummary> results(n);
      std::atomic<std::size_t> next{0}, finished{0};
      const bool dds = o->mode == "dds";
      const unsigned jobs = dds ? 1u : (o->jobs ? o->jobs : std::max(1u, std::thread::hardware_concurrency()));
      const bool bar = !o->quiet && ::isatty(2);
      const auto t0 = std::chrono::steady_clock::now();
      std::mutex print;
      const auto progress = [&](bool final) {
        const std::size_t f = finished.load();
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const int width = 30;
        const int filled = static_cast<int>(static_cast<double>(width) * static_cast<double>(f) / static_cast<double>(n));
        std::fprintf(stderr, "\r[%s%s] %zu/%zu episodes, %.1f s%s", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), f, n, el, final ? "\n" : "");
      };
      const auto worker = [&] {
        for (;;) {
          const std::size_t i = next.fetch_add(1);
          if (i >= n || runtime::stop_requested()) return;
          const std::uint64_t seed = o->first_seed + i;
          results[i] = dds ? sweep::run_dds({path, sc.name, seed, o->agents, o->runs_dir, o->flags.all()})
                           : sweep::run_inprocess(sc, seed);
          const std::size_t f = finished.fetch_add(1) + 1;
          if (bar && (dds || f % 256 == 0)) {
            std::lock_guard<std::mutex> l(print);
            progress(false);
          }
        }
      };
      sweep::run_on_threads(jobs, worker);
      if (bar) progress(true);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (runtime::stop_requested()) return runtime::kExitInterrupted;

      std::vector<double> steps, coop, back, groups, dist_end;
      std::size_t ok = 0, failed = 0;
      std::vector<std::string> errors;
      for (const auto& r : results) {
        if (did_not_run(r, failed, errors)) continue;
        ok += r.converged;
        if (r.converged) steps.push_back(static_cast<double>(r.steps));
        if (!r.to_cooperative.empty()) coop.push_back(static_cast<double>(r.to_cooperative.front()));
        if (!r.to_individual.empty()) back.push_back(static_cast<double>(r.to_individual.front()));
        for (auto g : r.group_sizes) groups.push_back(static_cast<double>(g));
        dist_end.push_back(r.final_distance);
      }
      const std::size_t ran = n - failed;
      nlohmann::json j = {
          {"scenario", sc.name},
          {"mode", o->mode},
          {"episodes", n},
          {"first_seed", o->first_seed},
          {"failed", failed},
          {"errors", errors},
          {"converged", ok},
          {"success_rate", ran ? static_cast<double>(ok) / static_cast<double>(ran) : 0.0},
          {"steps_to_source", dist(steps)},
          {"first_switch_to_cooperative", dist(coop)},
          {"first_switch_back", dist(back)},
          {"group_size", dist(groups)},
          {"final_distance", dist(dist_end)},
          {"elapsed_s", elapsed},
          {"jobs", jobs},
          {"episodes_per_min", elapsed > 0 ? 60.0 * static_cast<double>(n) / elapsed : 0.0},
      };
      nlohmann::json list = nlohmann::json::array();
      for (const auto& r : results) list.push_back(sweep::episode_json(r));
      std::vector<std::string> written;
      if (!o->out.empty()) {
        nlohmann::json full = j;
        full["list"] = list;
        try {
          written = write_sweep_out(o->out, sc.name, results, full);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "error: --out %s: %s\n", o->out.c_str(), e.what());
          return runtime::kExitFailure;
        }
        j["files"] = written;
      }
      if (o->episodes && o->json) j["list"] = list;
      if (o->json) {
        std::cout << j.dump(2) << std::endl;
      } else {
        const auto fmt = [](const nlohmann::json& d) {
          if (d["n"] == 0) return std::string("-");
          char b[128];
          std::snprintf(b, sizeof b, "median %.1f, p90 %.1f (%d episodes)", d["median"].get<double>(), d["p90"].get<double>(),
                        d["n"].get<int>());
          return std::string(b);
        };
        std::printf("%s: %zu/%zu reached the source (%.1f%%), %s mode, %u jobs\n", sc.name.c_str(), ok, ran,
                    100.0 * j["success_rate"].get<double>(), o->mode.c_str(), jobs);
        std::printf("  steps to the source:         %s\n", fmt(j["steps_to_source"]).c_str());
        std::printf("  first switch to cooperation: %s\n", fmt(j["first_switch_to_cooperative"]).c_str());
        std::printf("  first switch back:           %s\n", fmt(j["first_switch_back"]).c_str());
        std::printf("  group size:                  %s\n", fmt(j["group_size"]).c_str());
        std::printf("  %.2f s, %.0f episodes/min\n", elapsed, j["episodes_per_min"].get<double>());
        for (const auto& e : errors) std::printf("  failed: %s\n", e.c_str());
        for (const auto& f : written) std::printf("  wrote: %s\n", f.c_str());
      }
      return failed ? runtime::kExitFailure : runtime::kExitOk;
    }, o->json);
  });
}

}  // namespace swarm::cli
