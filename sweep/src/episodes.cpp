#include "swarm/sweep/episodes.hpp"

#include "swarm/core/quantile.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "swarm/field/world.hpp"
#include "swarm/launcher/run.hpp"
#include "swarm/report/mission.hpp"
#include "swarm/report/mission_record.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/sim/simulation.hpp"

namespace swarm::sweep {

nlohmann::json dist(const std::vector<double>& v) {
  if (v.empty()) return {{"n", 0}, {"median", nullptr}, {"p90", nullptr}};
  const auto number = [](std::optional<double> x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  return {{"n", v.size()},
          {"median", number(core::median(v))},
          {"p90", number(core::quantile(v, 0.9))},
          {"min", *std::min_element(v.begin(), v.end())},
          {"max", *std::max_element(v.begin(), v.end())}};
}

EpisodeSummary run_inprocess(const scenario::Scenario& base, std::uint64_t seed) {
  scenario::Scenario s = base;
  s.seed = seed;
  EpisodeSummary e;
  e.seed = seed;
  try {
    sim::EpisodeOptions o;
    o.record_trajectories = false;
    o.record_mission = false;
    o.stop_requested = runtime::stop_requested;  // Ctrl-C ends a long episode, not only the next one
    const sim::EpisodeResult r = sim::run_episode(s, o);
    e.converged = r.converged;
    e.steps = r.steps;
    e.final_distance = r.final_distance;
    e.to_cooperative = sim::cooperation_steps(r);
    e.to_individual = sim::back_switch_steps(r);
    // Each group's size when it formed, in the order of group ids (as `swarm run` lists them).
    std::map<msg::GroupId, std::size_t> sizes;
    for (const auto& g : r.groups)
      if (g.kind == "committed") sizes.emplace(g.group_id, g.members.size());
    for (const auto& [id, size] : sizes) e.group_sizes.push_back(size);
  } catch (const std::exception& ex) {
    e.error = ex.what();
  }
  return e;
}

namespace {

launcher::RunOptions run_options(const DdsEpisode& e) {
  launcher::RunOptions o;
  o.scenario = e.scenario;
  o.sets = e.sets;
  o.seed = e.seed;
  o.agents = e.agents;
  o.out_dir = run_dir(e);
  o.json = true;
  o.quiet = true;
  return o;
}

// A mission's figures from the summary's "tracking" or "surface" object (report::tracking_summary,
// report::surface_summary), the same for both modes.
void read_mission_figures(const nlohmann::json& t, bool track, MissionSummary& m) {
  if (track) {
    m.final_distance = t.value("final_distance", 0.0);
    m.estimate_error = t.value("estimate_error_second_half", 0.0);
    m.final_estimate_error = t.value("final_estimate_error", 0.0);
    m.merge_steps = t.value("merge_steps", std::vector<std::uint64_t>{});
    m.speed_estimate = t.value("speed_estimate_last_100", 0.0);
    for (const auto& x : t.value("targets", nlohmann::json::array()))
      m.targets.push_back(tracking::TargetFigures{x.value("target", 0), x.value("final_distance", 0.0),
                                                  x.value("estimate_error_second_half", 0.0),
                                                  x.value("final_estimate_error", 0.0)});
  } else {
    m.level_error = t.value("level_error_median", 0.0);
    m.max_level_error = t.value("level_error_max", 0.0);
    m.direction_error = t.value("direction_error_deg_median", 0.0);
    m.within20 = t.value("fraction_within_20deg", 0.0);
  }
}

}  // namespace

std::string run_dir(const DdsEpisode& e) {
  return e.runs_dir.empty() ? std::string() : e.runs_dir + "/" + e.name + "-s" + std::to_string(e.seed);
}

EpisodeSummary run_dds(const DdsEpisode& d) {
  EpisodeSummary e;
  e.seed = d.seed;
  try {
    const launcher::RunOutcome r = launcher::run_scenario(run_options(d));
    const auto& j = r.summary;
    e.converged = j.value("converged", false);
    e.steps = j.value("steps", 0ULL);
    e.final_distance = j.value("final_distance", 0.0);
    // The distinct steps of the switches to cooperation and back, in order (as sim's).
    if (j.contains("switches"))
      for (const auto& s : j["switches"]) {
        const std::string from = s.value("from", ""), to = s.value("to", "");
        const std::uint64_t st = s.value("step", 0ULL);
        if (from == "individual" && to == "cooperative") e.to_cooperative.push_back(st);
        if (from == "cooperative" && to == "individual") e.to_individual.push_back(st);
      }
    for (auto* v : {&e.to_cooperative, &e.to_individual}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    if (j.contains("groups"))
      for (const auto& g : j["groups"])
        if (g.contains("members")) e.group_sizes.push_back(g["members"].size());
    if (r.exit_code == runtime::kExitInterrupted) e.error = "interrupted";
  } catch (const std::exception& ex) {
    e.error = ex.what();
  }
  return e;
}

MissionEpisodes mission_episodes(const scenario::Scenario& s) {
  const sim::EpisodeResult r = sim::run_episode(s);
  const report::MissionRecord rec = report::mission_record(r);
  MissionEpisodes e;
  if (s.strategy.type == scenario::StrategyType::track_bearing) {
    e.track = report::tracking_episode(rec, &s.strategy.track);
  } else {
    const field::World world(s.world, s.seed);
    e.surface = report::surface_episode(rec, world.field());
  }
  return e;
}

MissionSummary run_mission(const scenario::Scenario& base, std::uint64_t seed) {
  scenario::Scenario s = base;
  s.seed = seed;
  MissionSummary m;
  m.seed = seed;
  try {
    const bool track = s.strategy.type == scenario::StrategyType::track_bearing;
    const MissionEpisodes e = mission_episodes(s);
    if (track && !e.track) throw std::runtime_error("the episode published no tracking estimate");
    if (!track && !e.surface) throw std::runtime_error("the episode published no surface estimate");
    read_mission_figures(
        track ? report::tracking_summary(*e.track) : report::surface_summary(*e.surface, s.strategy.surface.level),
        track, m);
  } catch (const std::exception& ex) {
    m.error = ex.what();
  }
  return m;
}

MissionSummary run_mission_dds(const DdsEpisode& d, bool track) {
  MissionSummary m;
  m.seed = d.seed;
  try {
    const launcher::RunOutcome r = launcher::run_scenario(run_options(d));
    const auto& j = r.summary;
    const nlohmann::json t = j.value(track ? "tracking" : "surface", nlohmann::json());
    if (r.exit_code == runtime::kExitInterrupted) {
      m.error = "interrupted";
    } else if (r.exit_code != runtime::kExitOk || !t.is_object()) {
      m.error = "swarm run ended with " + j.value("reason", std::string("?")) + " (exit " +
                std::to_string(r.exit_code) + (t.is_object() ? "" : ", no mission figures") + "), see " +
                j.value("run_dir", std::string("its run folder"));
    } else {
      read_mission_figures(t, track, m);
    }
  } catch (const std::exception& ex) {
    m.error = ex.what();
  }
  return m;
}

}  // namespace swarm::sweep
