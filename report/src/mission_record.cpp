#include "swarm/report/mission_record.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "swarm/surface/surface.hpp"

namespace swarm::report {

MissionRecord mission_record(const sim::EpisodeResult& r) {
  MissionRecord rec;
  rec.targets = r.targets;
  rec.estimates = r.estimate_log;
  for (std::size_t a = 0; a < r.trajectories.size(); ++a)
    for (std::size_t k = 0; k < r.trajectories[a].size(); ++k) {
      msg::Pose p;
      p.agent_id = static_cast<msg::AgentId>(a);
      p.step = static_cast<msg::Step>(k);
      p.position = r.trajectories[a][k];
      rec.poses.push_back(p);
    }
  for (const auto& e : r.events)
    if (e.kind == "groups_merged") {
      const auto d = nlohmann::json::parse(e.detail, nullptr, false);
      if (d.is_object() && d.contains("step") && d["step"].is_number_unsigned())
        rec.merge_steps.push_back(d["step"].get<msg::Step>());
    }
  return rec;
}

std::optional<tracking::TrackEpisode> tracking_episode(const MissionRecord& r, const scenario::TrackSpec* spec) {
  std::map<msg::Step, std::vector<tracking::Vec4>> targets;  // step -> by target_id
  for (const auto& t : r.targets) {
    if (t.target_id >= 16) continue;  // a scenario has at most 16 targets; a stray id from a faulty peer is not one
    auto& at = targets[t.step];
    const auto id = static_cast<std::size_t>(t.target_id);
    if (at.size() <= id) at.resize(id + 1, tracking::Vec4::Constant(std::nan("")));
    at[id] << t.position.x(), t.position.y(), t.velocity.x(), t.velocity.y();
  }
  if (targets.empty()) return std::nullopt;
  std::map<msg::AgentId, std::map<msg::Step, Vec2>> poses;  // agent -> step -> position (last life)
  for (const auto& p : r.poses) poses[p.agent_id][p.step] = p.position.head<2>();
  std::map<msg::Step, std::map<msg::GroupId, tracking::GroupState>>
      groups;  // step -> group -> state (the last published)
  for (const auto& est : r.estimates) {
    if (est.filter != "ekf" || est.state.size() != 4 || est.covariance.size() != 16) continue;
    tracking::GroupState g;
    g.id = static_cast<std::uint32_t>(est.group_id);
    g.centre = est.center.head<2>();
    g.cost = est.value;  // eq. (117), as the group computed it
    for (int i = 0; i < 4; ++i) g.estimate[i] = est.state[static_cast<std::size_t>(i)];
    for (int i = 0; i < 16; ++i) g.covariance.data()[i] = est.covariance[static_cast<std::size_t>(i)];
    for (const auto& t : est.targets) g.members.push_back(static_cast<int>(t.agent_id));
    groups[est.step][est.group_id] = std::move(g);
  }
  tracking::TrackEpisode e;
  {
    const std::set<msg::Step> merges(r.merge_steps.begin(), r.merge_steps.end());
    e.merge_steps.assign(merges.begin(), merges.end());
  }
  for (auto& [s, gs] : groups) {
    const auto t = targets.find(s);
    if (t == targets.end()) continue;
    tracking::TrackStep st;
    st.k = s;
    st.targets = t->second;
    for (const auto& [agent, by_step] : poses) {
      auto it = by_step.upper_bound(s + 1);  // where it moved at step s + 1 (or its last pose before)
      if (it == by_step.begin()) continue;
      st.agents.push_back(std::prev(it)->second);
    }
    bool complete = true;
    for (auto& [id, g] : gs) {
      g.target = spec && !g.members.empty() ? spec->target_of_agent(g.members.front()) : 0;
      if (static_cast<std::size_t>(g.target) >= st.targets.size() ||
          !st.targets[static_cast<std::size_t>(g.target)].allFinite()) {
        complete = false;  // its target's state of this step is not in the record
        break;
      }
      const tracking::Vec4& truth = st.targets[static_cast<std::size_t>(g.target)];
      g.distance = (g.centre - truth.head<2>()).norm();
      g.nees = tracking::BearingEkf(g.estimate, g.covariance).nees(truth);
      st.groups.push_back(g);
    }
    if (!complete) continue;
    // The convenience series follow the group of target 0 with the lowest id.
    const auto first = std::find_if(st.groups.begin(), st.groups.end(), [](const auto& g) { return g.target == 0; });
    const tracking::GroupState& g0 = first != st.groups.end() ? *first : st.groups.front();
    e.distance.push_back(g0.distance);
    e.position_error.push_back(
        (g0.estimate.head<2>() - st.targets[static_cast<std::size_t>(g0.target)].head<2>()).norm());
    e.speed_estimate.push_back(g0.estimate.tail<2>().norm());
    e.steps.push_back(std::move(st));
  }
  if (e.steps.empty()) return std::nullopt;
  return e;
}

std::optional<surface::SurfaceEpisode> surface_episode(const MissionRecord& r, const field::Field& f) {
  std::map<msg::Step, std::map<msg::AgentId, Vec3>> poses;  // step -> agent -> position (last life)
  for (const auto& p : r.poses) poses[p.step][p.agent_id] = p.position;
  // One estimate per step: the first one published for it.
  std::map<msg::Step, const msg::GroupEstimate*> by_step;
  for (const auto& est : r.estimates)
    if (est.filter == "surface" && est.state.size() == 10) by_step.emplace(est.step, &est);
  surface::SurfaceEpisode e;
  for (const auto& [step, est] : by_step) {
    const auto x = [&est = est](std::size_t i) { return est->state[i]; };
    surface::SurfaceStep st;
    st.k = step;
    st.centre = est->center;
    if (const auto it = poses.find(step); it != poses.end())
      for (const auto& [agent, at] : it->second) st.agents.push_back(at);
    st.true_value = f.value(st.centre);
    st.estimated_value = x(0);
    const surface::TaubinEstimate truth = surface::true_principal(f, st.centre);
    st.direction_error_deg = surface::direction_error_deg(truth, Vec3(x(4), x(5), x(6)));
    st.kappa1 = x(7);
    st.kappa2 = x(8);
    st.kappa_g = x(9);
    st.true_kappa1 = truth.kappa1;
    st.true_kappa2 = truth.kappa2;
    e.centre_value.push_back(st.true_value);
    e.direction_error.push_back(st.direction_error_deg);
    e.steps.push_back(std::move(st));
  }
  if (e.steps.empty()) return std::nullopt;
  return e;
}

}  // namespace swarm::report
