// The figures of a bearings-only tracking episode (thesis Sec. 6.4.5); see episode.hpp.
#include "swarm/tracking/episode.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/tracking/team.hpp"

namespace swarm::tracking {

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

}  // namespace swarm::tracking
