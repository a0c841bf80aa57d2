// In-process bearings-only tracking episode (thesis Sec. 6.4.5); see episode.hpp.
#include "swarm/tracking/episode.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/core/random.hpp"
#include "swarm/field/target.hpp"
#include "swarm/tracking/team.hpp"

namespace swarm::tracking {

namespace {

constexpr std::uint64_t kBearingStream = 0x4245415249ULL;  // "BEARI"

Vec2 step_towards(const Vec2& from, const Vec2& to, double max_step) {
  const Vec2 d = to - from;
  const double n = d.norm();
  return n <= max_step ? to : Vec2(from + d / n * max_step);
}

}  // namespace

TrackFigures figures(const TrackEpisode& e) {
  if (e.distance.empty() || e.position_error.size() != e.distance.size())
    throw std::invalid_argument("a tracking episode without steps has no figures");
  TrackFigures f;
  f.final_distance = e.distance.back();
  const std::size_t n = e.position_error.size();
  double sum = 0.0;
  for (std::size_t k = n / 2; k < n; ++k) sum += e.position_error[k];
  f.estimate_error = sum / static_cast<double>(n - n / 2);
  f.final_estimate_error = e.position_error.back();
  f.merge_steps = e.merge_steps;
  // Per target: the first of its groups at each step (the episode keeps a target's groups in id
  // order, and the report reads them so).
  const std::size_t nt = e.steps.front().targets.size();
  for (std::size_t t = 0; t < nt; ++t) {
    std::vector<double> dist, err;
    for (const auto& st : e.steps)
      for (const auto& g : st.groups)
        if (g.target == static_cast<int>(t) && t < st.targets.size()) {
          dist.push_back(g.distance);
          err.push_back((g.estimate.head<2>() - st.targets[t].head<2>()).norm());
          break;
        }
    if (dist.empty()) continue;
    TargetFigures tf;
    tf.target = static_cast<int>(t);
    tf.final_distance = dist.back();
    double sum = 0.0;
    for (std::size_t k = err.size() / 2; k < err.size(); ++k) sum += err[k];
    tf.estimate_error = sum / static_cast<double>(err.size() - err.size() / 2);
    tf.final_estimate_error = err.back();
    f.targets.push_back(tf);
  }
  return f;
}

TeamParams team_params(const scenario::Scenario& s) {
  const scenario::TrackSpec& p = s.strategy.track;
  TeamParams t;
  t.agents = s.agents.count;
  t.group_size = p.group_size;
  t.targets = static_cast<int>(p.targets.size());
  t.merge = p.merge;
  t.merge_params = MergeParams{p.memory, p.k1, p.k2, p.as_printed};
  t.dt = s.clock.dt;
  t.sigma_w = p.sigma_w;
  t.sigma_v = p.sigma_v;
  double fastest = 0.0;
  for (const auto& target : p.targets) fastest = std::max(fastest, target.velocity.head<2>().norm());
  t.step = (p.speed > 0.0 ? p.speed : fastest) * s.clock.dt;  // v per step
  t.cost_weight = p.cost_weight;
  t.p0_position = p.p0_position;
  t.p0_velocity = p.p0_velocity;
  return t;
}

TrackEpisode run_episode(const scenario::Scenario& s, std::uint64_t seed) {
  if (s.strategy.type != "track_bearing" || s.world.targets.empty())
    throw std::invalid_argument("tracking::run_episode needs strategy type track_bearing, not " + s.strategy.type);
  const scenario::TrackSpec& p = s.strategy.track;
  const double T = s.clock.dt;
  const int n = s.agents.count;
  const auto starts = scenario::start_positions(s, n);
  std::vector<Vec2> agents;
  for (const auto& a : starts) agents.emplace_back(a.head<2>());
  const Mat2 m = p.cost_weight * Mat2::Identity();
  TrackTeam team(team_params(s), agents);

  TrackEpisode out;
  const std::size_t nt = s.world.targets.size();
  std::vector<TeamBearing> bs(static_cast<std::size_t>(n) * nt);
  std::vector<Vec4> targets(nt);
  for (std::uint64_t k = 0; k < s.stop.max_steps; ++k) {
    for (std::size_t j = 0; j < nt; ++j) targets[j] = field::target_state(s.world.targets[j], static_cast<double>(k) * T);
    // S1: every agent's bearing of every target, eq. (103).
    for (int i = 0; i < n; ++i) {
      Rng rng(derive_seed(seed, {kBearingStream, static_cast<std::uint64_t>(i), k}));
      const Vec2& at = agents[static_cast<std::size_t>(i)];
      for (std::size_t j = 0; j < nt; ++j)
        bs[static_cast<std::size_t>(i) * nt + j] = {i, at, wrap_angle(bearing(targets[j].head<2>(), at) + p.sigma_w * rng.normal()),
                                                    static_cast<int>(j)};
    }
    // S2-S7 for every group (no group-formation service here: a target's groups merge at once);
    // then each agent steps (at most agents.max_step) towards its slot.
    if (team.step(bs)) {
      for (const int t : team.due()) team.merge(t);
      out.merge_steps.push_back(k);
    }
    for (int i = 0; i < n; ++i)
      if (const auto slot = team.slot_of(i)) {
        auto& a = agents[static_cast<std::size_t>(i)];
        a = step_towards(a, *slot, s.agents.max_step);
      }
    TrackStep st;
    st.k = k;
    st.targets = targets;
    st.agents = agents;
    for (const auto& g : team.groups()) {
      GroupState gs;
      gs.id = g.id;
      gs.members = g.members;
      gs.target = g.target;
      gs.centre = g.centre;
      gs.estimate = g.ekf.state();
      gs.covariance = g.ekf.covariance();
      gs.cost = tracking_cost(g.centre, gs.estimate.head<2>(), m);
      const Vec4& truth = targets[static_cast<std::size_t>(g.target)];
      gs.distance = (g.centre - truth.head<2>()).norm();
      gs.nees = g.ekf.nees(truth);
      st.groups.push_back(std::move(gs));
    }
    const GroupState& g0 = st.groups.front();
    out.distance.push_back(g0.distance);
    out.position_error.push_back((g0.estimate.head<2>() - targets[static_cast<std::size_t>(g0.target)].head<2>()).norm());
    out.speed_estimate.push_back(g0.estimate.tail<2>().norm());
    out.steps.push_back(std::move(st));
  }
  return out;
}

}  // namespace swarm::tracking
