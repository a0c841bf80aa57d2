// The summary of a recorded run (summary.json, summary.txt) and the lines of a mission run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "run_figures.hpp"
#include "swarm/report/report.hpp"

namespace swarm::report {
using json = nlohmann::json;

json summarise(const RunData& r, const field::Field* f) {
  json agents = json::array();
  for (const auto& [a, ps] : r.poses) {
    double path = 0;
    for (std::size_t i = 1; i < ps.size(); ++i)
      path += std::hypot(ps[i].x - ps[i - 1].x, ps[i].y - ps[i - 1].y, ps[i].z - ps[i - 1].z);
    json j = {{"agent", a}, {"poses", ps.size()}, {"path_length", path}};
    if (!ps.empty()) {
      const auto& p = ps.back();
      j["last_step"] = p.step;
      j["final_position"] = {p.x, p.y, p.z};
      j["final_mode"] = p.mode;
      if (f) j["distance_to_source"] = f->distance_to_minimum(Vec3(p.x, p.y, p.z));
    }
    if (auto it = r.readings.find(a); it != r.readings.end()) {
      j["readings"] = it->second.size();
      double best = std::numeric_limits<double>::infinity();
      for (const auto& x : it->second) best = std::min(best, x.value);
      if (std::isfinite(best)) j["min_reading"] = best;
    }
    agents.push_back(j);
  }
  json switches = json::array();
  for (const auto& s : r.switches)
    switches.push_back({{"agent", s.agent}, {"step", s.step}, {"from", s.from}, {"to", s.to}, {"reason", s.reason}});
  json groups = json::array();
  for (const auto& [g, es] : r.estimates) {
    const GroupInfo* gi = r.group_info.count(g) ? &r.group_info.at(g) : nullptr;
    json j = {{"group", g}, {"name", r.group_name(g)}, {"estimates", es.size()}};
    if (gi && gi->leader >= 0) j["leader"] = gi->leader;
    if (gi && gi->formed_step >= 0) j["formed_step"] = gi->formed_step;
    if (!es.empty()) {
      j["first_step"] = es.front().step;
      j["last_step"] = es.back().step;
      if (es.back().has_trace) j["final_covariance_trace"] = es.back().trace;
      j["final_snr"] = es.back().snr;
    }
    groups.push_back(j);
  }
  json timeline = json::array();
  for (const auto& m : memberships(r))
    timeline.push_back({{"agent", m.agent},
                        {"group", m.group},
                        {"name", r.group_name(m.group)},
                        {"from_step", m.from},
                        {"to_step", m.to}});
  // Why each group formed and dissolved (the groups' announcements), as groups.png labels them.
  json changes = json::array();
  for (const auto& c : r.group_changes)
    changes.push_back({{"group", c.group},
                       {"name", r.group_name(c.group)},
                       {"step", c.step},
                       {"change", c.formed ? c.change : std::string("dissolved")},
                       {"reason", c.reason}});
  return {
      {"group_timeline", timeline},
      {"group_changes", changes},
      {"scenario", r.scenario_name},
      {"seed", r.seed},
      {"command_line", r.command_line},
      {"versions", {{"swarm", r.swarm_version}, {"dds", r.dds_version}}},
      {"steps", r.max_step},
      {"duration_s", r.ended_wall_s > r.started_wall_s ? json(r.ended_wall_s - r.started_wall_s) : json(nullptr)},
      {"agents", agents},
      {"switches", switches},
      {"groups", r.groups},
      {"estimates", groups},
      {"events", r.events},
      {"faults", r.faults},
      {"dropped_readings", r.dropped_readings},
      {"recording", r.has_completeness ? json{{"recorded_everything", r.recorded_everything}, {"missing", r.missing}}
                                       : json{{"recorded_everything", nullptr}, {"missing", json::array()}}}};
}

std::string text_of(const json& s, const std::vector<std::string>& pictures) {
  std::ostringstream o;
  char buf[200];
  o << "run of " << s["scenario"].get<std::string>() << " (seed " << s["seed"] << "): " << s["steps"] << " steps, "
    << s["agents"].size() << " agents, " << s["switches"].size() << " switches, " << s["groups"] << " groups, "
    << s["faults"] << " faults\n";
  for (const auto& a : s["agents"]) {
    std::snprintf(buf, sizeof buf, "  agent %-4lld path %8.3f", static_cast<long long>(a["agent"].get<std::int64_t>()),
                  a["path_length"].get<double>());
    o << buf;
    if (a.contains("distance_to_source")) {
      std::snprintf(buf, sizeof buf, "  final distance to source %.3f", a["distance_to_source"].get<double>());
      o << buf;
    }
    if (a.contains("min_reading")) {
      std::snprintf(buf, sizeof buf, "  best reading %.4g", a["min_reading"].get<double>());
      o << buf;
    }
    o << "\n";
  }
  o << mission_text(s);
  const auto& rec = s["recording"];
  if (rec["recorded_everything"].is_null())
    o << "  recording: not checked (the recorder did not finish)\n";
  else if (rec["recorded_everything"].get<bool>())
    o << "  recording: recorded everything\n";
  else
    for (const auto& m : rec["missing"]) o << "  recording: missing " << m.get<std::string>() << "\n";
  for (const auto& p : pictures) o << "  picture: " << p << "\n";
  return o.str();
}

std::string mission_text(const nlohmann::json& s) {
  std::ostringstream o;
  char buf[240];
  if (s.contains("tracking") && s["tracking"].is_object()) {
    const auto& t = s["tracking"];
    const auto& fe = t["final_estimate"];
    const auto& ft = t["final_target"];
    std::snprintf(buf, sizeof buf, "  tracking: target at (%.3f, %.3f), estimated (%.3f, %.3f) moving (%.3f, %.3f)\n",
                  ft[0].get<double>(), ft[1].get<double>(), fe[0].get<double>(), fe[1].get<double>(),
                  fe[2].get<double>(), fe[3].get<double>());
    o << buf;
    std::snprintf(buf, sizeof buf,
                  "            group-target distance %.3f, estimate error %.3f (second half's mean), %.3f at the end; "
                  "merges: ",
                  t["final_distance"].get<double>(), t["estimate_error_second_half"].get<double>(),
                  t["final_estimate_error"].get<double>());
    o << buf << (t["merge_steps"].empty() ? std::string("none") : "at steps " + t["merge_steps"].dump()) << "\n";
  } else if (s.contains("tracking")) {
    o << "  tracking: no figures (the recording has no target or no group estimate)\n";
  }
  if (s.contains("surface") && s["surface"].is_object()) {
    const auto& t = s["surface"];
    std::snprintf(buf, sizeof buf,
                  "  level surface C = %g, from step %lld: |z(r_c) - C| median %.3f (max %.3f); principal direction "
                  "off by %.1f deg (median), %.0f%% of steps within 20 deg\n",
                  t["level"].get<double>(), static_cast<long long>(t["from_step"].get<std::int64_t>()),
                  t["level_error_median"].get<double>(), t["level_error_max"].get<double>(),
                  t["direction_error_deg_median"].get<double>(), 100.0 * t["fraction_within_20deg"].get<double>());
    o << buf;
  } else if (s.contains("surface")) {
    o << "  level surface: no figures (the recording has no surface estimate)\n";
  }
  return o.str();
}

}  // namespace swarm::report
