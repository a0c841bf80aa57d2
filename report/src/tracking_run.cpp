#include "tracking_run.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "swarm/recorder/query.hpp"
#include "swarm/report/mission_record.hpp"

namespace swarm::report {

MissionRecord mission_record(sqlite3* db) {
  using recorder::Query;
  MissionRecord r;
  {
    Query q(db, "SELECT step, target_id, x, y, vx, vy FROM targets ORDER BY step, id");
    while (q.next()) {
      msg::TargetState t;
      t.step = static_cast<msg::Step>(q.i(0));
      t.target_id = static_cast<std::uint32_t>(q.i(1));
      t.position = Vec3(q.d(2), q.d(3), 0.0);
      t.velocity = Vec3(q.d(4), q.d(5), 0.0);
      r.targets.push_back(t);
    }
  }
  {
    Query q(db, "SELECT agent_id, incarnation, step, x, y, z FROM poses ORDER BY agent_id, incarnation, id");
    while (q.next()) {
      msg::Pose p;
      p.agent_id = static_cast<msg::AgentId>(q.i(0));
      p.incarnation = static_cast<std::uint32_t>(q.i(1));
      p.step = static_cast<msg::Step>(q.i(2));
      p.position = Vec3(q.d(3), q.d(4), q.d(5));
      r.poses.push_back(p);
    }
  }
  {
    // The mission filters' estimates, as the agents published them (a row whose JSON does not
    // parse is left out: the figures are made of what can be read).
    Query q(db,
            "SELECT step, group_id, estimator_id, cx, cy, cz, value, state, covariance, targets, filter FROM estimates "
            "WHERE filter IN ('ekf', 'surface') ORDER BY step, group_id, id");
    while (q.next()) {
      msg::GroupEstimate e;
      e.step = static_cast<msg::Step>(q.i(0));
      e.group_id = static_cast<msg::GroupId>(q.i(1));
      e.estimator_id = static_cast<msg::AgentId>(q.i(2));
      e.center = Vec3(q.d(3), q.d(4), q.d(5));
      e.value = q.d(6);
      e.filter = q.s(10);
      const auto state = nlohmann::json::parse(q.s(7), nullptr, false);
      const auto cov = nlohmann::json::parse(q.s(8), nullptr, false);
      const auto slots = nlohmann::json::parse(q.s(9), nullptr, false);
      try {
        if (state.is_array()) e.state = state.get<std::vector<double>>();
        if (cov.is_array()) e.covariance = cov.get<std::vector<double>>();
        if (slots.is_array())
          for (const auto& s : slots) e.targets.push_back(msg::FormationTarget{s.value("agent", 0u), Vec3::Zero()});
      } catch (const nlohmann::json::exception&) {
        continue;
      }
      r.estimates.push_back(std::move(e));
    }
  }
  {
    Query q(db, "SELECT json_extract(detail, '$.step') FROM events WHERE kind = 'groups_merged'");
    while (q.next())
      if (!q.null(0)) r.merge_steps.push_back(static_cast<msg::Step>(q.i(0)));
  }
  return r;
}

std::optional<tracking::TrackEpisode> tracking_run(sqlite3* db, const scenario::TrackSpec* spec) {
  return tracking_episode(mission_record(db), spec);
}

nlohmann::json tracking_summary(const tracking::TrackEpisode& e, std::size_t every) {
  using json = nlohmann::json;
  const tracking::TrackFigures f = tracking::figures(e);
  const auto vec = [](const auto& v) {
    json a = json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
    return a;
  };
  const tracking::TrackStep& last = e.steps.back();
  json groups = json::array();
  for (const auto& g : last.groups)
    groups.push_back({{"group", g.id},
                      {"members", g.members},
                      {"target", g.target},
                      {"centre", vec(g.centre)},
                      {"estimate", vec(g.estimate)},
                      {"distance", g.distance},
                      {"nees", g.nees}});
  // Fig. 33: the estimated target speed once the estimate has settled, the mean over the last 100 steps.
  double late_speed = 0.0;
  const std::size_t n = e.speed_estimate.size(), from = n > 100 ? n - 100 : 0;
  for (std::size_t i = from; i < n; ++i) late_speed += e.speed_estimate[i] / static_cast<double>(n - from);
  json series = json::array();
  for (std::size_t i = 0; i < e.steps.size(); ++i)
    if (i % std::max<std::size_t>(every, 1) == 0 || i + 1 == e.steps.size())
      series.push_back({{"step", e.steps[i].k}, {"distance", e.distance[i]}, {"estimate_error", e.position_error[i]}});
  return {{"steps", e.steps.size()},
          {"final_distance", f.final_distance},
          {"estimate_error_second_half", f.estimate_error},
          {"final_estimate_error", f.final_estimate_error},
          {"merge_steps", f.merge_steps},
          {"speed_estimate_last_100", late_speed},
          {"targets",
           [&] {
             json a = json::array();
             for (const auto& t : f.targets)
               a.push_back({{"target", t.target},
                            {"final_distance", t.final_distance},
                            {"estimate_error_second_half", t.estimate_error},
                            {"final_estimate_error", t.final_estimate_error}});
             return a;
           }()},
          {"final_target", vec(last.targets.front())},
          {"final_targets",
           [&] {
             json a = json::array();
             for (const auto& t : last.targets) a.push_back(vec(t));
             return a;
           }()},
          {"final_estimate", vec(last.groups.front().estimate)},
          {"groups_at_end", groups},
          {"over_steps", series}};
}

}  // namespace swarm::report
