#include "tracking_run.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "swarm/recorder/query.hpp"

namespace swarm::report {

std::optional<tracking::TrackEpisode> tracking_run(sqlite3* db, const scenario::TrackSpec* spec) {
  using recorder::Query;
  std::map<std::int64_t, std::vector<tracking::Vec4>> targets;  // step -> by target_id
  {
    // target_id < 16: a scenario has at most 16 targets; a stray id from a faulty peer is not one.
    Query q(db, "SELECT step, target_id, x, y, vx, vy FROM targets WHERE target_id < 16 ORDER BY step, id");
    while (q.next()) {
      auto& at = targets[q.i(0)];
      const auto id = static_cast<std::size_t>(q.i(1));
      if (at.size() <= id) at.resize(id + 1, tracking::Vec4::Constant(std::nan("")));
      at[id] << q.d(2), q.d(3), q.d(4), q.d(5);
    }
  }
  if (targets.empty()) return std::nullopt;
  std::map<std::int64_t, std::map<std::int64_t, Vec2>> poses;  // agent -> step -> position (last life)
  {
    Query q(db, "SELECT agent_id, step, x, y FROM poses ORDER BY agent_id, incarnation, id");
    while (q.next()) poses[q.i(0)][q.i(1)] = Vec2(q.d(2), q.d(3));
  }
  std::map<std::int64_t, std::map<std::int64_t, tracking::GroupState>> groups;  // step -> group -> state
  {
    Query q(db,
            "SELECT step, group_id, cx, cy, state, covariance, targets, value FROM estimates WHERE filter = 'ekf' "
            "ORDER BY step, group_id, id");
    while (q.next()) {
      const auto state = nlohmann::json::parse(q.s(4), nullptr, false);
      const auto cov = nlohmann::json::parse(q.s(5), nullptr, false);
      const auto slots = nlohmann::json::parse(q.s(6), nullptr, false);
      if (!state.is_array() || state.size() != 4 || !cov.is_array() || cov.size() != 16) continue;
      tracking::GroupState g;
      g.id = static_cast<std::uint32_t>(q.i(1));
      g.centre = Vec2(q.d(2), q.d(3));
      g.cost = q.d(7);  // eq. (117), as the group computed it
      for (int i = 0; i < 4; ++i) g.estimate[i] = state[static_cast<std::size_t>(i)].get<double>();
      for (int i = 0; i < 16; ++i) g.covariance.data()[i] = cov[static_cast<std::size_t>(i)].get<double>();
      if (slots.is_array())
        for (const auto& t : slots) g.members.push_back(t.value("agent", 0));
      groups[q.i(0)][q.i(1)] = std::move(g);
    }
  }
  tracking::TrackEpisode e;
  {
    std::set<std::uint64_t> merges;
    Query q(db, "SELECT json_extract(detail, '$.step') FROM events WHERE kind = 'groups_merged'");
    while (q.next())
      if (!q.null(0)) merges.insert(static_cast<std::uint64_t>(q.i(0)));
    e.merge_steps.assign(merges.begin(), merges.end());
  }
  for (auto& [s, gs] : groups) {
    const auto t = targets.find(s);
    if (t == targets.end()) continue;
    tracking::TrackStep st;
    st.k = static_cast<std::uint64_t>(s);
    st.targets = t->second;
    for (const auto& [agent, by_step] : poses) {
      auto it = by_step.upper_bound(s + 1);  // where it moved at step s + 1 (or its last pose before)
      if (it == by_step.begin()) continue;
      st.agents.push_back(std::prev(it)->second);
    }
    bool complete = true;
    for (auto& [id, g] : gs) {
      g.target = spec && !g.members.empty() ? spec->target_of_agent(g.members.front()) : 0;
      if (static_cast<std::size_t>(g.target) >= st.targets.size() || !st.targets[static_cast<std::size_t>(g.target)].allFinite()) {
        complete = false;  // its target's state of this step is not in the recording
        break;
      }
      const tracking::Vec4& truth = st.targets[static_cast<std::size_t>(g.target)];
      g.distance = (g.centre - truth.head<2>()).norm();
      g.nees = tracking::BearingEkf(g.estimate, g.covariance).nees(truth);
      st.groups.push_back(std::move(g));
    }
    if (!complete) continue;
    // The convenience series follow the group of target 0 with the lowest id (as in the episode).
    const auto first = std::find_if(st.groups.begin(), st.groups.end(), [](const auto& g) { return g.target == 0; });
    const tracking::GroupState& g0 = first != st.groups.end() ? *first : st.groups.front();
    e.distance.push_back(g0.distance);
    e.position_error.push_back((g0.estimate.head<2>() - st.targets[static_cast<std::size_t>(g0.target)].head<2>()).norm());
    e.speed_estimate.push_back(g0.estimate.tail<2>().norm());
    e.steps.push_back(std::move(st));
  }
  if (e.steps.empty()) return std::nullopt;
  return e;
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
    groups.push_back({{"group", g.id}, {"members", g.members}, {"target", g.target}, {"centre", vec(g.centre)}, {"estimate", vec(g.estimate)},
                      {"distance", g.distance}, {"nees", g.nees}});
  json series = json::array();
  for (std::size_t i = 0; i < e.steps.size(); ++i)
    if (i % std::max<std::size_t>(every, 1) == 0 || i + 1 == e.steps.size())
      series.push_back({{"step", e.steps[i].k}, {"distance", e.distance[i]}, {"estimate_error", e.position_error[i]}});
  return {{"steps", e.steps.size()},
          {"final_distance", f.final_distance},
          {"estimate_error_second_half", f.estimate_error},
          {"final_estimate_error", f.final_estimate_error},
          {"merge_steps", f.merge_steps},
          {"targets", [&] {
             json a = json::array();
             for (const auto& t : f.targets)
               a.push_back({{"target", t.target}, {"final_distance", t.final_distance},
                            {"estimate_error_second_half", t.estimate_error}, {"final_estimate_error", t.final_estimate_error}});
             return a;
           }()},
          {"final_target", vec(last.targets.front())},
          {"final_targets", [&] {
             json a = json::array();
             for (const auto& t : last.targets) a.push_back(vec(t));
             return a;
           }()},
          {"final_estimate", vec(last.groups.front().estimate)},
          {"groups_at_end", groups},
          {"over_steps", series}};
}

}  // namespace swarm::report
