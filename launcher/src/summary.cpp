// The run's summary: built from the plan, what was observed and how the processes ended (pure),
// and printed for a human (format_summary).
#include "summary.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/core/quantile.hpp"
#include "swarm/launcher/verdict.hpp"
#include "swarm/report/report.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::launcher {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json_file(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return nullptr;
  json j = json::parse(f, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

// "ids 0, 3-499" from sorted ids.
std::string id_ranges(const std::vector<int>& ids) {
  std::string out = ids.size() == 1 ? "id " : "ids ";
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    out += (i ? ", " : "") + std::to_string(ids[i]) + (j > i ? "-" + std::to_string(ids[j]) : "");
    i = j + 1;
  }
  return out;
}

// Message counts over the field service's and the agents' reports; the group-formation
// protocol's (swarm/group/msg) from the agents' alone.
struct Counts {
  std::uint64_t sent = 0, received = 0, dropped = 0;
  std::uint64_t group_sent = 0, group_received = 0;
  void add(const json& rep) {
    if (!rep.is_object() || !rep.contains("topics")) return;
    for (const auto& [topic, c] : rep["topics"].items()) {
      sent += c.value("written", 0ULL);
      received += c.value("received", 0ULL);
      dropped += c.value("dropped", 0ULL);
    }
  }
  void add_group(const json& rep) {
    if (rep.contains("topics") && rep["topics"].contains("swarm/group/msg")) {
      group_sent += rep["topics"]["swarm/group/msg"].value("written", 0ULL);
      group_received += rep["topics"]["swarm/group/msg"].value("received", 0ULL);
    }
  }
};

// One row per agent: what its report says, else what the observer saw of it.
struct AgentRows {
  json rows = json::array();
  std::vector<msg::Pose> final_poses;
  std::vector<double> rss;
};
AgentRows agent_rows(const LaunchPlan& plan, const mission::Referee& referee, const Observed& seen,
                     const Reports& reports, const Ending& end, Counts& counts) {
  const scenario::Scenario& sc = plan.sc;
  AgentRows out;
  for (int i = 0; i < plan.agents; ++i) {
    const std::string name = "agent-" + std::to_string(i);
    const json& rep = reports.agents[static_cast<std::size_t>(i)];
    const auto pid = end.pids.find(name);
    json a = {{"id", i}, {"pid", pid == end.pids.end() ? 0 : pid->second}};
    if (const auto it = end.pack_of.find(name); it != end.pack_of.end()) a["process"] = it->second;
    if (const auto it = end.containers.find(name); it != end.containers.end()) a["container"] = it->second;
    msg::Pose p;
    p.agent_id = static_cast<msg::AgentId>(i);
    bool have = false;
    if (auto it = seen.poses.find(p.agent_id); it != seen.poses.end()) {
      p = it->second;
      have = true;
    }
    if (rep.is_object()) {
      const auto& fp = rep["final_position"];
      p.position = Vec3(fp[0].get<double>(), fp[1].get<double>(), fp[2].get<double>());
      have = true;
      a["mode"] = rep.value("mode", "unknown");
      a["steps"] = rep.value("steps", 0);
      a["end"] = rep.value("reason", "");
      a["rss_mb"] = rep.value("rss_mb", 0.0);
      out.rss.push_back(rep.value("rss_mb", 0.0));
      counts.add(rep);
      counts.add_group(rep);
    } else {
      a["mode"] = have ? msg::to_string(p.mode) : "unknown";
      a["end"] = sc.agents.is_external(i) ? "external (not started by swarm run)"
                                          : "no report (the process did not finish cleanly)";
    }
    if (sc.agents.is_external(i)) a["external"] = true;
    a["final_position"] = have ? json::array({p.position.x(), p.position.y(), p.position.z()}) : json(nullptr);
    a["distance_to_source"] =
        have && sc.world.targets.empty() && sc.strategy.type != scenario::StrategyType::surface_curve
            ? json(referee.distance_to_source(p.position))
            : json(nullptr);
    if (have) out.final_poses.push_back(p);
    out.rows.push_back(a);
  }
  return out;
}

// The mission's switches, groups and faults as the observer saw them.
json switches_json(const Observed& seen) {
  json switches = json::array();
  for (const auto& s : seen.switches)
    switches.push_back({{"step", s.step},
                        {"agent", s.agent_id},
                        {"from", msg::to_string(s.from)},
                        {"to", msg::to_string(s.to)},
                        {"reason", s.reason}});
  return switches;
}
json groups_json(const Observed& seen) {
  json groups = json::array();
  for (const auto& [id, g] : seen.groups)
    groups.push_back(
        {{"id", id},
         {"name", report::readable_group_name(static_cast<std::int64_t>(id), static_cast<std::int64_t>(g.formed_step))},
         {"members", g.members},
         {"n_min", g.n_min},
         {"formed_step", g.formed_step},
         {"dissolved_step", g.dissolved_step ? json(*g.dissolved_step) : json(nullptr)},
         {"changes", g.changes}});
  return groups;
}
json faults_json(const Observed& seen) {
  json faults = json::array();
  for (const auto& e : seen.events)
    if (e.kind.rfind("fault", 0) == 0)
      faults.push_back({{"step", e.step}, {"kind", e.kind}, {"detail", json::parse(e.detail, nullptr, false)}});
  return faults;
}

// Samples the processes' ingress checks rejected (docs/SECURITY.md), from their reports.
json rejected_json(const Reports& reports, const Observed& seen) {
  json rejected = {{"total", 0}, {"by", json::array()}};
  const auto add_rejected = [&](const std::string& process, const json& list) {
    if (!list.is_array()) return;
    for (const auto& r : list) {
      json row = r;
      row["process"] = process;
      rejected["total"] = rejected["total"].get<std::uint64_t>() + r.value("count", 0ULL);
      rejected["by"].push_back(row);
    }
  };
  add_rejected("field_service", reports.field.is_object() ? reports.field.value("rejected", json()) : json());
  for (std::size_t i = 0; i < reports.agents.size(); ++i)
    if (reports.agents[i].is_object())
      add_rejected("agent-" + std::to_string(i), reports.agents[i].value("rejected", json()));
  if (reports.recorder.is_object()) add_rejected("recorder", reports.recorder.value("rejected", json()));
  add_rejected("launcher", seen.launcher_rejections);
  return rejected;
}

std::string end_reason(const Observed& seen, const Reports& reports, const Ending& end) {
  return end.interrupted             ? "interrupted"
         : end.none_started          ? "aborted: every agent process exited before the world's first step"
         : end.aborted               ? "aborted: an agent exited and the scenario says on_agent_exit: abort"
         : reports.field.is_object() ? reports.field.value("reason", std::string("unknown"))
                                     : (seen.stopped ? seen.stop_reason : "field service failed");
}

// The summary's rejected samples: the total and the first ten rows.
std::string rejected_text(const json& s) {
  std::ostringstream o;
  if (s.contains("rejected") && s["rejected"].value("total", 0ULL) > 0) {
    const auto& r = s["rejected"];
    o << "  rejected samples: " << r["total"] << " (the ingress checks, docs/SECURITY.md)\n";
    std::size_t shown = 0;
    for (const auto& row : r["by"]) {
      if (++shown > 10) {
        o << "    ... " << (r["by"].size() - 10) << " more in summary.json\n";
        break;
      }
      o << "    " << row.value("count", 0ULL) << " " << row.value("topic", std::string()) << " by "
        << json(row.value("writer", std::string())).dump(-1, ' ', false, json::error_handler_t::replace) << ": "
        << row.value("reason", std::string()) << " (at " << row.value("process", std::string()) << ")\n";
    }
  }
  return o.str();
}

}  // namespace

Observed observed(Observer& obs) {
  Observed o;
  o.step = obs.step();
  o.stopped = obs.stopped();
  o.stop_reason = obs.stop_reason();
  o.poses = obs.poses();
  o.switches = obs.switches();
  o.groups = obs.groups();
  o.events = obs.events();
  o.violations = obs.violations();
  o.all_ready_at = obs.all_ready_at();
  o.agents_ready = obs.ready_times().size();
  if (obs.mirror())
    o.mirrored = {{"poses", obs.mirror()->written().poses},
                  {"readings", obs.mirror()->written().readings},
                  {"estimates", obs.mirror()->written().estimates}};
  o.launcher_rejections = runtime::rejections_json(obs.participant().ingress().counts());
  return o;
}

Reports read_reports(const std::string& run_dir, int agents) {
  Reports r;
  r.field = read_json_file(fs::path(run_dir) / "field_service.report.json");
  for (int i = 0; i < agents; ++i)
    r.agents.push_back(read_json_file(fs::path(run_dir) / ("agent-" + std::to_string(i) + ".report.json")));
  r.recorder = read_json_file(fs::path(run_dir) / "recorder.report.json");
  return r;
}

RunOutcome build_summary(const LaunchPlan& plan, const mission::Referee& referee, const Observed& seen,
                         const Reports& reports, const Ending& end) {
  const scenario::Scenario& sc = plan.sc;
  const json& recorded = reports.recorded;
  json recording = recorded["recording"];
  recording["lost"] = end.lost;
  recording["complete"] = end.lost.empty();
  std::vector<std::string> violations = seen.violations;
  if (!recorded["invariant_violations"].is_null()) {
    violations.clear();  // the recorded run's check is the complete one
    for (const auto& v : recorded["violations"]) violations.push_back(v.get<std::string>());
  }
  Counts counts;
  counts.add(reports.field);
  const AgentRows agents = agent_rows(plan, referee, seen, reports, end, counts);
  const json& field_rep = reports.field;
  const msg::Step steps = field_rep.is_object() ? field_rep.value("steps", seen.step) : seen.step;
  const mission::Verdict v = referee.judge(steps, agents.final_poses);
  const std::string reason = end_reason(seen, reports, end);
  const bool converged = reason == "converged";
  // A mission without a source to reach (tracking, Sec. 6.4; a level surface, Ch. VII) succeeds
  // by running its course.
  const bool tracking = !sc.world.targets.empty();
  const bool surface = sc.strategy.type == scenario::StrategyType::surface_curve;
  const bool succeeded = converged || ((tracking || surface) && reason == "max_steps");
  const std::vector<double>& rss = agents.rss;

  json summary = {
      {"scenario", sc.name},
      {"scenario_path", plan.path},
      {"seed", sc.seed},
      {"steps", steps},
      {"converged", converged},
      {"reason", reason},
      {"final_distance", agents.final_poses.empty() || tracking || surface ? json(nullptr) : json(v.min_distance)},
      {"wall_time_s", end.wall_time_s},
      {"agents", agents.rows},
      {"switches", switches_json(seen)},
      {"groups", groups_json(seen)},
      {"faults", faults_json(seen)},
      {"invariant_violations",
       recorded["invariant_violations"].is_null() ? json(seen.violations.size()) : recorded["invariant_violations"]},
      {"violations", violations},
      {"recording", recording},
      {"report_dir", recorded["report_dir"]},
      {"pictures", recorded["pictures"]},
      {"process_failures", end.failures},
      {"rejected", rejected_json(reports, seen)},
      {"messages",
       {{"sent", counts.sent},
        {"received", counts.received},
        {"dropped", counts.dropped},
        {"group_protocol", {{"sent", counts.group_sent}, {"received", counts.group_received}}}}},
      {"processes", {{"agent_processes", plan.agent_processes}, {"agents_per_process", plan.per_process}}},
      {"startup",
       {{"all_agents_ready_s", seen.all_ready_at ? json(*seen.all_ready_at) : json(nullptr)},
        {"agents_ready", seen.agents_ready},
        {"rss_mb_per_agent_median", rss.empty() ? json(nullptr) : json(*core::median(rss))},
        {"rss_mb_per_agent_max", rss.empty() ? json(nullptr) : json(*std::max_element(rss.begin(), rss.end()))}}},
      {"isolation", {{"mode", plan.isolation}}},
      {"security", end.security},
      {"dds_domain", end.domain},
      {"dds_naming", plan.naming == dds::Naming::ros2 ? json{{"naming", "ros2"}, {"mirrored", seen.mirrored}}
                                                      : json{{"naming", "swarm"}}},
      {"run_dir", end.run_dir},
  };
  if (tracking) summary["tracking"] = recorded.contains("tracking") ? recorded["tracking"] : json(nullptr);
  if (surface) summary["surface"] = recorded.contains("surface") ? recorded["surface"] : json(nullptr);
  RunOutcome out;
  out.summary = std::move(summary);
  // A run whose record lost data is not a success, whatever the mission did (verdict.hpp).
  out.exit_code = end.interrupted ? runtime::kExitInterrupted
                                  : (succeeded && end.lost.empty() ? runtime::kExitOk : runtime::kExitFailure);
  return out;
}

ExitVerdict judge_exit(const ChildExit& e, bool injected, const scenario::Scenario& sc) {
  ExitVerdict v;
  const bool clean = e.code == 0 && e.signal == 0;  // agents exit 0 only on the world's stop
  if (clean || injected) return v;
  v.failure = true;
  v.what = e.name + " (pid " + std::to_string(e.pid) + ") " + e.describe();
  v.abort = e.name != "field_service" && sc.on_agent_exit == scenario::OnAgentExit::abort;
  return v;
}

AgentEnds agent_ends(const std::vector<ChildExit>& exits, const LaunchPlan& plan) {
  std::map<std::string, const ChildExit*> last;
  for (const auto& e : exits)
    if (e.name.rfind("agent-", 0) == 0 || plan.pack_size(e.name) > 0) last[e.name] = &e;
  AgentEnds ends;
  for (const auto& [name, e] : last) {
    const std::size_t agents = name.rfind("agent-", 0) == 0 ? 1 : plan.pack_size(name);
    if (e->code == 0 && e->signal == 0)
      ends.finished += agents;
    else if (e->expected)
      ends.stopped += agents;
    else
      ends.failed += agents;
  }
  return ends;
}

std::string format_summary(const json& s) {
  std::ostringstream o;
  char buf[160];
  const bool tracking = s.contains("tracking"), surface = s.contains("surface");
  o << "\nscenario " << s["scenario"].get<std::string>() << ", seed " << s["seed"] << ": "
    << (tracking                     ? "tracked the target for "
        : surface                    ? "tracked the level surface for "
        : s["converged"].get<bool>() ? "converged after "
                                     : "did not converge after ")
    << s["steps"] << " steps (" << s["reason"].get<std::string>() << ")";
  if (!s["final_distance"].is_null()) {
    std::snprintf(buf, sizeof buf, ", closest agent %.3f from the source", s["final_distance"].get<double>());
    o << buf;
  }
  std::snprintf(buf, sizeof buf, ", %.1f s wall time\n", s["wall_time_s"].get<double>());
  o << buf;
  o << "  agent    pid   mode         steps  final position              distance\n";
  // Agents with nothing to show (no pose seen, no report) are counted, not listed: an interrupted
  // start of 500 agents is two lines, not 500 rows of "unknown".
  std::vector<int> never_started, silent;
  for (const auto& a : s["agents"]) {
    if (!a["final_position"].is_null() || a.value("mode", std::string()) != "unknown") continue;
    (a.value("pid", 0) == 0 ? never_started : silent).push_back(a["id"].get<int>());
  }
  for (const auto& a : s["agents"]) {
    if (a["final_position"].is_null() && a.value("mode", std::string()) == "unknown") continue;
    std::string pos = "-";
    if (!a["final_position"].is_null()) {
      std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", a["final_position"][0].get<double>(),
                    a["final_position"][1].get<double>(), a["final_position"][2].get<double>());
      pos = buf;
    }
    std::snprintf(
        buf, sizeof buf, "  %-5d %7d  %-12s %5d  %-26s %s\n", a["id"].get<int>(), a["pid"].get<int>(),
        a.value("mode", std::string("?")).c_str(), a.value("steps", 0), pos.c_str(),
        a["distance_to_source"].is_null() ? "-" : std::to_string(a["distance_to_source"].get<double>()).c_str());
    o << buf;
  }
  if (!never_started.empty())
    o << "  " << never_started.size() << (never_started.size() == 1 ? " agent" : " agents") << " never started ("
      << id_ranges(never_started) << ")\n";
  if (!silent.empty())
    o << "  " << silent.size() << (silent.size() == 1 ? " agent" : " agents")
      << " started but sent no pose and wrote no report (" << id_ranges(silent) << ")\n";
  if (s.contains("processes")) {
    const auto& pr = s["processes"];
    o << "  processes: " << pr.value("agent_processes", 0) << " agent processes, " << pr.value("agents_per_process", 1)
      << (pr.value("agents_per_process", 1) > 1 ? " agents each (pack mode)\n" : " agent each\n");
  }
  const auto& m = s["messages"];
  o << "  messages: " << m["sent"] << " sent, " << m["received"] << " received, " << m["dropped"]
    << " dropped readings\n";
  const auto& st = s["startup"];
  if (!st["all_agents_ready_s"].is_null()) {
    std::snprintf(buf, sizeof buf,
                  "  startup: every agent saw every other after %.3f s; RSS per agent %.1f MB (median)\n",
                  st["all_agents_ready_s"].get<double>(),
                  st["rss_mb_per_agent_median"].is_null() ? 0.0 : st["rss_mb_per_agent_median"].get<double>());
    o << buf;
  }
  o << "  groups: " << s["groups"].size() << ", switches: " << s["switches"].size()
    << ", faults: " << s["faults"].size() << ", invariant violations: " << s["invariant_violations"] << "\n";
  for (const auto& v : s["violations"]) o << "    ! " << v.get<std::string>() << "\n";
  for (const auto& f : s["process_failures"]) o << "    ! " << f.get<std::string>() << "\n";
  o << rejected_text(s);
  if (s.contains("recording")) o << recording_text(s["recording"]);
  o << report::mission_text(s);
  if (s.contains("pictures") && !s["pictures"].empty()) {
    o << "  pictures:";
    for (const auto& p : s["pictures"]) o << " " << fs::path(p.get<std::string>()).filename().string();
    o << " in " << s["report_dir"].get<std::string>() << "\n";
  }
  o << "  run folder: " << s["run_dir"].get<std::string>() << "\n";
  return o.str();
}

}  // namespace swarm::launcher
