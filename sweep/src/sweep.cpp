#include "swarm/sweep/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "swarm/report/distribution.hpp"
#include "swarm/report/mission.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/sweep/episodes.hpp"
#include "swarm/sweep/pool.hpp"
#include "swarm/sweep/table.hpp"
#include "swarm/thesis/reference.hpp"

namespace swarm::sweep {
namespace {

namespace fs = std::filesystem;
using thesis::Metric;

// True (and counted in `failed`, the first five kept in `errors`) if episode `r` did not run.
template <class Result>
bool did_not_run(const Result& r, std::size_t& failed, std::vector<std::string>& errors) {
  if (r.error.empty()) return false;
  ++failed;
  if (errors.size() < 5) errors.push_back("seed " + std::to_string(r.seed) + ": " + r.error);
  return true;
}

// The thesis's figure for `metric` of the scenario's experiment, when it has one (Sec. 6.3's
// reference results, thesis/reference.hpp).
std::optional<report::ThesisMark> thesis_mark(const std::string& scenario, Metric metric, const char* prefix = "") {
  const thesis::Experiment* e = thesis::by_scenario(scenario);
  if (!e) return std::nullopt;
  for (const auto& c : e->checks)
    if (c.metric == metric && c.source == thesis::Source::Sweep && std::isfinite(c.lo) && std::isfinite(c.hi))
      return report::ThesisMark{c.lo, c.hi, prefix + c.thesis};
  return std::nullopt;
}

report::Distribution histogram(const std::string& scenario, const char* name, const std::string& what,
                               const char* xlabel, std::vector<double> v, std::optional<report::ThesisMark> mark,
                               bool integer, const char* counted, std::size_t of) {
  report::Distribution d;
  d.name = name, d.title = scenario + ": " + what, d.xlabel = xlabel, d.values = std::move(v);
  d.integer = integer, d.counted = counted, d.of = of;
  d.thesis = std::move(mark);
  return d;
}

// DIR/episodes.csv, DIR/sweep.json (`j`) and the pictures; the files written.
std::vector<std::string> write_out(const std::string& dir, const std::string& csv, const nlohmann::json& j,
                                   const std::vector<report::Distribution>& pictures) {
  std::vector<std::string> files;
  const auto at = [&](const char* name) { return (fs::path(dir) / name).string(); };
  try {
    write_text(at("episodes.csv"), csv);
    files.push_back(at("episodes.csv"));
    write_text(at("sweep.json"), j.dump(2) + "\n");
    files.push_back(at("sweep.json"));
    for (const auto& d : pictures)
      for (auto& f : report::distribution_picture(d, dir)) files.push_back(std::move(f));
  } catch (const std::exception& e) {
    throw OutError(e.what());
  }
  return files;
}

// Every episode of the sweep, into its slot; the sweep's wall time.
template <class Result>
double run_all(const SweepRequest& r, std::vector<Result>& results, unsigned jobs,
               const std::function<Result(std::uint64_t seed)>& episode) {
  const std::size_t n = results.size();
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::mutex mu;
  for_each_index(
      n, jobs, [&](std::size_t i) { results[i] = episode(r.first_seed + i); }, [] { return runtime::stop_requested(); },
      [&](std::size_t, std::size_t finished) {
        if (!r.progress) return;
        std::lock_guard<std::mutex> l(mu);
        r.progress(finished, n, elapsed());
      });
  return elapsed();
}

nlohmann::json common(const scenario::Scenario& sc, const SweepRequest& r, std::size_t failed,
                      const std::vector<std::string>& errors, double elapsed, unsigned jobs) {
  return {{"scenario", sc.name},
          {"mode", to_string(r.mode)},
          {"episodes", r.seeds},
          {"first_seed", r.first_seed},
          {"failed", failed},
          {"errors", errors},
          {"elapsed_s", elapsed},
          {"jobs", jobs},
          {"episodes_per_min", elapsed > 0 ? 60.0 * static_cast<double>(r.seeds) / elapsed : 0.0}};
}

SweepResult sweep_sources(const scenario::Scenario& sc, const SweepRequest& r) {
  const bool dds = r.mode == Mode::dds;
  const unsigned jobs = dds ? 1u : jobs_for(r.jobs);
  std::vector<EpisodeSummary> results(r.seeds);
  const double elapsed = run_all<EpisodeSummary>(r, results, jobs, [&](std::uint64_t seed) {
    return dds ? run_dds({r.path, sc.name, seed, r.agents, r.runs_dir, r.sets}) : run_inprocess(sc, seed);
  });
  SweepResult out;
  if (runtime::stop_requested()) {
    out.interrupted = true;
    return out;
  }
  std::vector<double> steps, coop, back, groups, dist_end;
  std::size_t ok = 0;
  std::vector<std::string> errors;
  for (const auto& e : results) {
    if (did_not_run(e, out.failed, errors)) continue;
    ok += e.converged;
    if (e.converged) steps.push_back(static_cast<double>(e.steps));
    if (!e.to_cooperative.empty()) coop.push_back(static_cast<double>(e.to_cooperative.front()));
    if (!e.to_individual.empty()) back.push_back(static_cast<double>(e.to_individual.front()));
    for (auto g : e.group_sizes) groups.push_back(static_cast<double>(g));
    dist_end.push_back(e.final_distance);
  }
  const std::size_t ran = r.seeds - out.failed;
  nlohmann::json& j = out.summary = common(sc, r, out.failed, errors, elapsed, jobs);
  j["converged"] = ok;
  j["success_rate"] = ran ? static_cast<double>(ok) / static_cast<double>(ran) : 0.0;
  j["steps_to_source"] = dist(steps);
  j["first_switch_to_cooperative"] = dist(coop);
  j["first_switch_back"] = dist(back);
  j["group_size"] = dist(groups);
  j["final_distance"] = dist(dist_end);
  out.list = nlohmann::json::array();
  for (const auto& e : results) out.list.push_back(episode_json(e));
  if (!r.out.empty()) {
    nlohmann::json full = j;
    full["list"] = out.list;
    const std::string& s = sc.name;
    out.written = write_out(r.out, episodes_csv(results), full,
                            {histogram(s, "steps_to_source", "steps to the source (episodes that reached it)", "steps",
                                       steps, thesis_mark(s, Metric::StepsToSource), true, "episodes", ran),
                             histogram(s, "first_switch_to_cooperative", "first switch to cooperation", "step", coop,
                                       thesis_mark(s, Metric::FirstCooperation), true, "episodes", ran),
                             histogram(s, "first_switch_back", "first switch back to individual", "step", back,
                                       thesis_mark(s, Metric::FirstBackSwitch), true, "episodes", ran),
                             histogram(s, "group_sizes", "size of each committed group", "agents", groups,
                                       thesis_mark(s, Metric::FirstGroupSize, "first group: "), true, "groups", 0),
                             histogram(s, "final_distance", "final distance to the source", "distance", dist_end,
                                       std::nullopt, false, "episodes", ran)});
    j["files"] = out.written;
  }
  return out;
}

SweepResult sweep_missions(const scenario::Scenario& sc, const SweepRequest& r) {
  const bool track = sc.strategy.type == scenario::StrategyType::track_bearing;
  const bool dds = r.mode == Mode::dds;
  const unsigned jobs = dds ? 1u : jobs_for(r.jobs);
  std::vector<MissionSummary> results(r.seeds);
  const double elapsed = run_all<MissionSummary>(r, results, jobs, [&](std::uint64_t seed) {
    return dds ? run_mission_dds({r.path, sc.name, seed, r.agents, r.runs_dir, r.sets}, track) : run_mission(sc, seed);
  });
  SweepResult out;
  if (runtime::stop_requested()) {
    out.interrupted = true;
    return out;
  }
  std::vector<double> fd, ee, fee, merge, lev, maxlev, dir, within;
  std::size_t merged = 0;
  std::map<int, std::pair<std::vector<double>, std::vector<double>>> per_target;  // final distance, estimate error
  std::vector<std::string> errors;
  for (const auto& e : results) {
    if (did_not_run(e, out.failed, errors)) continue;
    if (track) {
      fd.push_back(e.final_distance);
      ee.push_back(e.estimate_error);
      fee.push_back(e.final_estimate_error);
      merged += !e.merge_steps.empty();
      if (!e.merge_steps.empty()) merge.push_back(static_cast<double>(e.merge_steps.front()));
      for (const auto& t : e.targets) {
        per_target[t.target].first.push_back(t.final_distance);
        per_target[t.target].second.push_back(t.estimate_error);
      }
    } else {
      lev.push_back(e.level_error);
      maxlev.push_back(e.max_level_error);
      dir.push_back(e.direction_error);
      within.push_back(e.within20);
    }
  }
  nlohmann::json& j = out.summary = common(sc, r, out.failed, errors, elapsed, jobs);
  j["mission"] = to_string(sc.strategy.type);
  if (track) {
    j["final_distance"] = dist(fd);
    j["estimate_error"] = dist(ee);
    j["final_estimate_error"] = dist(fee);
    j["merged"] = merged;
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
  if (!r.picture.empty()) {
    // The first seed's episode again (deterministic: the same one the figures above counted).
    scenario::Scenario s1 = sc;
    s1.seed = r.first_seed;
    const std::string title = sc.name + " seed " + std::to_string(r.first_seed);
    const MissionEpisodes e = mission_episodes(s1);
    std::vector<std::string> files;
    if (e.track)
      files = report::tracking_pictures(*e.track, r.picture, title);
    else if (e.surface)
      files = report::surface_pictures(*e.surface, s1, r.picture, title);
    j["pictures"] = files;
  }
  out.list = nlohmann::json::array();
  for (const auto& e : results) out.list.push_back(mission_episode_json(e, track));
  if (!r.out.empty()) {
    nlohmann::json full = j;
    full["list"] = out.list;
    const std::size_t ran = r.seeds - out.failed;
    const std::string& s = sc.name;
    const auto pic = [&](const char* name, const std::string& what, const char* xlabel, const std::vector<double>& v,
                         Metric m, bool integer) {
      return histogram(s, name, what, xlabel, v, thesis_mark(s, m), integer, "episodes", ran);
    };
    out.written = write_out(
        r.out, missions_csv(results, track), full,
        track ? std::vector<report::Distribution>{pic("final_distance", "final group-target distance", "distance", fd,
                                                      Metric::FinalDistance, false),
                                                  pic("estimate_error", "estimate error (second half)", "distance", ee,
                                                      Metric::EstimateError, false),
                                                  pic("first_merge_step", "first merge", "step", merge,
                                                      Metric::FirstMergeStep, true)}
              : std::vector<report::Distribution>{pic("level_error", "median |z(r_c) - C| (second half)", "level error",
                                                      lev, Metric::LevelError, false),
                                                  pic("direction_error", "median |direction error| (second half)",
                                                      "degrees", dir, Metric::DirectionErrorDeg, false),
                                                  pic("within_20deg", "fraction of steps within +-20 deg (second half)",
                                                      "fraction", within, Metric::WithinTwentyDeg, false)});
    j["files"] = out.written;
  }
  return out;
}

std::string format(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* f, ...) {
  char b[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(b, sizeof b, f, ap);
  va_end(ap);
  return b;
}

// "median M, p90 P (N episodes)", or "-" for none.
std::string figure(const nlohmann::json& d, const char* number, const char* unit = "") {
  if (d["n"] == 0) return "-";
  const std::string f = std::string("median ") + number + "%s, p90 " + number + "%s (%d episodes)";
  char b[200];
  std::snprintf(b, sizeof b, f.c_str(), d["median"].get<double>(), unit, d["p90"].get<double>(), unit,
                d["n"].get<int>());
  return b;
}

}  // namespace

const char* to_string(Mode m) { return m == Mode::dds ? "dds" : "inprocess"; }

SweepResult run_sweep(const scenario::Scenario& sc, const SweepRequest& r) {
  return scenario::is_mission(sc.strategy.type) ? sweep_missions(sc, r) : sweep_sources(sc, r);
}

std::string summary_text(const nlohmann::json& j) {
  std::string s;
  const auto n = j.value("episodes", std::uint64_t{0});
  const std::size_t ran = n - j.value("failed", std::size_t{0});
  const std::string name = j.value("scenario", ""), mode = j.value("mode", "");
  const unsigned jobs = j.value("jobs", 0u);
  if (j.contains("mission")) {
    const std::string mission = j["mission"].get<std::string>();
    s += format("%s: %zu/%llu episodes ran, %s mission, %s mode, %u jobs\n", name.c_str(), ran,
                static_cast<unsigned long long>(n), mission.c_str(), mode.c_str(), jobs);
    if (scenario::parse_enum<scenario::StrategyType>(mission) == scenario::StrategyType::track_bearing) {
      s += "  final group-target distance: " + figure(j["final_distance"], "%.3g") + "\n";
      s += "  estimate error (2nd half):   " + figure(j["estimate_error"], "%.3g") + "\n";
      s += "  final estimate error:        " + figure(j["final_estimate_error"], "%.3g") + "\n";
      s += format("  merged:                      %zu/%zu episodes; first merge step ", j["merged"].get<std::size_t>(),
                  ran) +
           figure(j["first_merge_step"], "%.3g") + "\n";
      if (j.contains("targets")) {
        s += "  (the figures above are target 0's)\n";
        for (const auto& t : j["targets"])
          s += format("  target %d: final distance ", t["target"].get<int>()) + figure(t["final_distance"], "%.3g") +
               "; estimate error " + figure(t["estimate_error"], "%.3g") + "\n";
      }
    } else {
      s += format("  second half, |z(r_c) - C| (C = %g): ", j["level"].get<double>()) +
           figure(j["level_error"], "%.3g") + "\n";
      s += "  max |z(r_c) - C|:            " + figure(j["max_level_error"], "%.3g") + "\n";
      s += "  |direction error|:           " + figure(j["direction_error_deg"], "%.3g", " deg") + "\n";
      s += "  fraction within +-20 deg:    " + figure(j["fraction_within_20deg"], "%.3g") + "\n";
    }
  } else {
    s += format("%s: %zu/%zu reached the source (%.1f%%), %s mode, %u jobs\n", name.c_str(),
                j.value("converged", std::size_t{0}), ran, 100.0 * j.value("success_rate", 0.0), mode.c_str(), jobs);
    s += "  steps to the source:         " + figure(j["steps_to_source"], "%.1f") + "\n";
    s += "  first switch to cooperation: " + figure(j["first_switch_to_cooperative"], "%.1f") + "\n";
    s += "  first switch back:           " + figure(j["first_switch_back"], "%.1f") + "\n";
    s += "  group size:                  " + figure(j["group_size"], "%.1f") + "\n";
  }
  s += format("  %.2f s, %.0f episodes/min\n", j.value("elapsed_s", 0.0), j.value("episodes_per_min", 0.0));
  for (const auto& e : j.value("errors", nlohmann::json::array())) s += "  failed: " + e.get<std::string>() + "\n";
  for (const auto& f : j.value("pictures", nlohmann::json::array())) s += "  picture: " + f.get<std::string>() + "\n";
  for (const auto& f : j.value("files", nlohmann::json::array())) s += "  wrote: " + f.get<std::string>() + "\n";
  return s;
}

}  // namespace swarm::sweep
