#include "swarm/reproduce/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "swarm/core/quantile.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/sweep/episodes.hpp"
#include "swarm/sweep/pool.hpp"

namespace fs = std::filesystem;

namespace swarm::reproduce {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The expected wall time of an in-process episode (on 2 threads) and of a multi-process run, per
// agent-step of the scenario's step limit, as measured on a 2-core machine. Only the fraction and
// the ETA use them: the ETA scales them by the time the work done so far took.
double episode_seconds(double agent_steps) { return 1.2e-5 * agent_steps; }
double run_seconds(double agent_steps) { return 5.0 + 7e-4 * agent_steps; }  // start-up, discovery, report

struct Work {
  const thesis::Experiment* experiment = nullptr;
  std::string path;
  scenario::Scenario scenario;
  bool mission = false, track = false;
  std::vector<sweep::EpisodeSummary> episodes;
  std::vector<sweep::MissionSummary> missions;
  sweep::EpisodeSummary run;
  sweep::MissionSummary run_mission;
  double sweep_cpu_s = 0.0, run_s = 0.0;
  double agent_steps() const {
    return static_cast<double>(scenario.agents.count) * static_cast<double>(scenario.stop.max_steps);
  }
};

Measured measure(std::vector<double> v, std::size_t of, bool rate) {
  Measured m;
  m.of = of;
  m.n = v.size();
  if (rate) {  // v holds one 0/1 per episode
    const double k = static_cast<double>(std::count(v.begin(), v.end(), 1.0));
    m.value = m.p10 = m.p90 = of ? k / static_cast<double>(of) : std::nan("");
    return m;
  }
  m.value = core::median(v).value_or(std::nan(""));
  m.p10 = core::quantile(v, 0.1).value_or(std::nan(""));
  m.p90 = core::quantile(v, 0.9).value_or(std::nan(""));
  return m;
}

// One value per episode that gives one (rates: 1 or 0 for every episode).
std::vector<double> values(thesis::Metric m, const std::vector<sweep::EpisodeSummary>& eps) {
  using M = thesis::Metric;
  std::vector<double> v;
  for (const auto& e : eps) {
    if (!e.error.empty()) continue;
    switch (m) {
      case M::SuccessRate: v.push_back(e.converged ? 1.0 : 0.0); break;
      case M::StepsToSource:
        if (e.converged) v.push_back(static_cast<double>(e.steps));
        break;
      case M::FirstCooperation:
        if (!e.to_cooperative.empty()) v.push_back(static_cast<double>(e.to_cooperative.front()));
        break;
      case M::NeverCooperates: v.push_back(e.to_cooperative.empty() ? 1.0 : 0.0); break;
      case M::FirstBackSwitch:
        if (!e.to_individual.empty()) v.push_back(static_cast<double>(e.to_individual.front()));
        break;
      case M::CooperationSwitches: v.push_back(static_cast<double>(e.to_cooperative.size())); break;
      case M::FirstGroupSize:
        if (!e.group_sizes.empty()) v.push_back(static_cast<double>(e.group_sizes.front()));
        break;
      default: break;
    }
  }
  return v;
}
std::vector<double> values(thesis::Metric m, const std::vector<sweep::MissionSummary>& eps) {
  using M = thesis::Metric;
  std::vector<double> v;
  for (const auto& e : eps) {
    if (!e.error.empty()) continue;
    switch (m) {
      case M::FinalDistance: v.push_back(e.final_distance); break;
      case M::EstimateError: v.push_back(e.estimate_error); break;
      case M::MergedRate: v.push_back(e.merge_steps.empty() ? 0.0 : 1.0); break;
      case M::FirstMergeStep:
        if (!e.merge_steps.empty()) v.push_back(static_cast<double>(e.merge_steps.front()));
        break;
      case M::EstimatedSpeed: v.push_back(e.speed_estimate); break;
      case M::DirectionErrorDeg: v.push_back(e.direction_error); break;
      case M::WithinTwentyDeg: v.push_back(e.within20); break;
      case M::LevelError: v.push_back(e.level_error); break;
      default: break;
    }
  }
  return v;
}

template <class T>
std::size_t ran(const std::vector<T>& eps) {
  return static_cast<std::size_t>(std::count_if(eps.begin(), eps.end(), [](const T& e) { return e.error.empty(); }));
}

// What the multi-process run did, in one line.
std::string outcome(const Work& w) {
  char b[200];
  if (w.track) {
    std::snprintf(b, sizeof b, "final group-target distance %.2f, estimate error %.2f%s", w.run_mission.final_distance,
                  w.run_mission.estimate_error,
                  w.run_mission.merge_steps.empty()
                      ? ""
                      : (", merged at step " + std::to_string(w.run_mission.merge_steps.front())).c_str());
  } else if (w.mission) {
    std::snprintf(b, sizeof b, "|direction error| %.1f deg, %.0f%% of steps within +-20 deg, |z(r_c) - C| %.2f",
                  w.run_mission.direction_error, 100.0 * w.run_mission.within20, w.run_mission.level_error);
  } else {
    std::string s = w.run.converged ? "reached the source after " + std::to_string(w.run.steps) + " steps"
                                    : "did not reach the source in " + std::to_string(w.run.steps) + " steps";
    if (!w.run.to_cooperative.empty())
      s += ", first switch to cooperation at step " + std::to_string(w.run.to_cooperative.front());
    if (!w.run.group_sizes.empty()) s += ", first group of " + std::to_string(w.run.group_sizes.front());
    return s;
  }
  return b;
}

ExperimentResult evaluate(const Work& w, const Options& o) {
  ExperimentResult r;
  r.experiment = w.experiment;
  r.episodes = o.seeds;
  r.sweep_s = w.sweep_cpu_s;
  r.run_s = w.run_s;
  const auto note_errors = [&](const auto& eps) {
    for (const auto& e : eps)
      if (!e.error.empty()) {
        ++r.failed;
        if (r.errors.size() < 5) r.errors.push_back("seed " + std::to_string(e.seed) + ": " + e.error);
      }
  };
  if (w.mission)
    note_errors(w.missions);
  else
    note_errors(w.episodes);
  r.ran = o.runs;
  r.run_seed = w.scenario.seed;
  if (o.runs) {
    r.run_dir = "runs/" + w.scenario.name + "-s" + std::to_string(w.scenario.seed);
    r.run_error = w.mission ? w.run_mission.error : w.run.error;
    if (!r.run_error.empty())
      r.errors.push_back("multi-process run: " + r.run_error);
    else
      r.run_outcome = outcome(w);
  }
  bool ok = r.failed == 0 && r.run_error.empty();
  for (const auto& c : w.experiment->checks) {
    CheckResult cr{c, {}, true};
    const bool rate = thesis::is_rate(c.metric);
    if (c.source == thesis::Source::Sweep) {
      cr.measured = w.mission ? measure(values(c.metric, w.missions), ran(w.missions), rate)
                              : measure(values(c.metric, w.episodes), ran(w.episodes), rate);
    } else if (o.runs) {
      cr.measured = w.mission ? measure(values(c.metric, std::vector{w.run_mission}), r.run_error.empty() ? 1 : 0, rate)
                              : measure(values(c.metric, std::vector{w.run}), r.run_error.empty() ? 1 : 0, rate);
    } else {
      cr.measured.value = std::nan("");
    }
    if (!c.informational) {
      // No multi-process run asked for: a run's check is not counted (the table says "not run").
      if (c.source == thesis::Source::Run && !o.runs)
        cr.pass = true;
      else
        cr.pass = !std::isnan(cr.measured.value) && thesis::passes(c, cr.measured.value);
      ok = ok && cr.pass;
    }
    r.checks.push_back(cr);
  }
  r.passed = ok;
  // The run's pictures (swarm run draws them into RUN_DIR/report), copied beside the report.
  for (const auto& f : w.experiment->figures) {
    FigureResult fr{f, ""};
    if (o.runs) {
      const fs::path src = fs::path(o.out_dir) / r.run_dir / "report" / (f.picture + ".png");
      const std::string rel = "figures/" + w.experiment->id + "-" + f.picture + ".png";
      std::error_code ec;
      if (fs::exists(src, ec)) {
        fs::create_directories(fs::path(o.out_dir) / "figures");
        fs::copy_file(src, fs::path(o.out_dir) / rel, fs::copy_options::overwrite_existing, ec);
        if (!ec) fr.file = rel;
      }
    }
    r.figures.push_back(fr);
  }
  return r;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

std::vector<const thesis::Experiment*> select(const std::vector<std::string>& only) {
  std::vector<const thesis::Experiment*> out;
  for (const auto& e : thesis::experiments()) {
    bool take = only.empty();
    for (const auto& s : only) take = take || s == e.section || s == e.id || s == e.scenario;
    if (take) out.push_back(&e);
  }
  for (const auto& s : only) {
    const bool any = std::any_of(thesis::experiments().begin(), thesis::experiments().end(),
                                 [&](const auto& e) { return s == e.section || s == e.id || s == e.scenario; });
    if (!any) {
      std::string valid;
      for (const auto& e : thesis::experiments()) {
        if (valid.find(e.section + ",") == std::string::npos) valid += e.section + ", ";
      }
      std::string ids;
      for (const auto& e : thesis::experiments()) ids += (ids.empty() ? "" : ", ") + e.id;
      throw std::invalid_argument("--only " + s + ": no thesis experiment is " + s +
                                  "; sections: " + valid.substr(0, valid.size() - 2) + "; experiments: " + ids);
    }
  }
  return out;
}

std::string progress_line(const Progress& p, int width) {
  const auto clock = [](double s) {
    const long t = std::lround(std::max(0.0, s));
    char b[32];
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
    return std::string(b);
  };
  const double f = std::clamp(p.fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::lround(f * width));
  std::string s = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                  std::string(static_cast<std::size_t>(width - filled), '.') + "] ";
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3.0f%% ", 100.0 * f);
  s += pct + p.what + ", " + clock(p.elapsed_s);
  s += p.eta_s >= 0 ? ", about " + clock(p.eta_s) + " left" : std::string(", estimating");
  return s;
}

Result run(const Options& o, const std::function<void(const Progress&)>& progress) {
  const auto selected = select(o.only);
  if (o.out_dir.empty()) throw std::invalid_argument("no output folder given");
  if (o.seeds == 0) throw std::invalid_argument("seeds must be at least 1");
  // Every scenario is loaded (and checked) before anything runs.
  std::vector<Work> work;
  for (const auto* e : selected) {
    Work w;
    w.experiment = e;
    w.path = scenario::resolve_scenario(e->scenario, o.scenarios_dir);
    w.scenario = scenario::load_scenario_file(w.path);
    w.mission = scenario::is_mission(w.scenario.strategy.type);
    w.track = w.scenario.strategy.type == scenario::StrategyType::track_bearing;
    if (w.mission)
      w.missions.resize(o.seeds);
    else
      w.episodes.resize(o.seeds);
    work.push_back(std::move(w));
  }
  fs::create_directories(o.out_dir);

  // The expected seconds of everything, for the fraction done and the ETA.
  double total = 0.0;
  for (const auto& w : work)
    total +=
        episode_seconds(w.agent_steps()) * static_cast<double>(o.seeds) + (o.runs ? run_seconds(w.agent_steps()) : 0.0);
  std::mutex mu;
  double done = 0.0;
  const auto t0 = Clock::now();
  std::size_t episodes_done = 0;
  const std::size_t episodes_total = work.size() * o.seeds;
  const auto report = [&](double cost, const std::string& what) {
    std::lock_guard<std::mutex> l(mu);
    done += cost;
    if (!progress) return;
    Progress p;
    p.fraction = total > 0 ? done / total : 1.0;
    p.elapsed_s = since(t0);
    p.eta_s = done > 0 && p.elapsed_s > 2.0 ? std::max(0.0, p.elapsed_s * (total - done) / done) : -1.0;
    p.what = what;
    progress(p);
  };

  Result res;
  res.seeds = o.seeds;
  res.jobs = sweep::jobs_for(o.jobs);

  // Phase 1: every experiment's in-process episodes, one queue for all cores (the long 7.4 ones first).
  std::vector<std::pair<std::size_t, std::uint64_t>> queue;  // (work index, seed)
  std::vector<std::size_t> order(work.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return work[a].agent_steps() > work[b].agent_steps(); });
  for (const std::size_t i : order)
    for (std::uint64_t s = 1; s <= o.seeds; ++s) queue.emplace_back(i, s);
  sweep::for_each_index(
      queue.size(), res.jobs,
      [&](std::size_t q) {
        const auto [i, seed] = queue[q];
        Work& w = work[i];
        const auto t = Clock::now();
        if (w.mission)
          w.missions[seed - 1] = sweep::run_mission(w.scenario, seed);
        else
          w.episodes[seed - 1] = sweep::run_inprocess(w.scenario, seed);
        const double s = since(t);
        std::size_t k;
        {
          std::lock_guard<std::mutex> l(mu);
          w.sweep_cpu_s += s;
          k = ++episodes_done;
        }
        report(episode_seconds(w.agent_steps()),
               "sweeps: " + std::to_string(k) + "/" + std::to_string(episodes_total) + " episodes");
      },
      [] { return runtime::stop_requested(); });
  res.sweeps_s = since(t0);

  // Phase 2: one real multi-process run per experiment, one at a time (each takes the machine).
  if (o.runs) {
    const auto t1 = Clock::now();
    for (std::size_t i = 0; i < work.size() && !runtime::stop_requested(); ++i) {
      Work& w = work[i];
      report(0.0, "run " + std::to_string(i + 1) + "/" + std::to_string(work.size()) + ": " + w.scenario.name);
      const sweep::DdsEpisode d{w.path, w.scenario.name, w.scenario.seed, std::nullopt, o.out_dir + "/runs", {}};
      std::error_code ec;
      fs::remove_all(sweep::run_dir(d), ec);  // a previous reproduce's run of the same seed
      const auto t = Clock::now();
      if (w.mission)
        w.run_mission = sweep::run_mission_dds(d, w.track);
      else
        w.run = sweep::run_dds(d);
      w.run_s = since(t);
      report(run_seconds(w.agent_steps()),
             "run " + std::to_string(i + 1) + "/" + std::to_string(work.size()) + ": " + w.scenario.name + " done");
    }
    res.runs_s = since(t1);
  }
  res.elapsed_s = since(t0);
  if (runtime::stop_requested()) {
    res.interrupted = true;
    return res;
  }

  res.passed = true;
  for (const auto& w : work) {
    res.experiments.push_back(evaluate(w, o));
    res.passed = res.passed && res.experiments.back().passed;
  }
  write_file(fs::path(o.out_dir) / "REPORT.md", markdown(res));
  write_file(fs::path(o.out_dir) / "index.html", html(res));
  res.files = {"REPORT.md", "index.html", "reproduce.json"};
  for (const auto& e : res.experiments)
    for (const auto& f : e.figures)
      if (!f.file.empty()) res.files.push_back(f.file);
  write_file(fs::path(o.out_dir) / "reproduce.json", to_json(res).dump(2) + "\n");
  return res;
}

}  // namespace swarm::reproduce
