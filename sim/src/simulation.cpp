#include "swarm/sim/simulation.hpp"

#include <map>

#include "swarm/agent/from_scenario.hpp"
#include "swarm/field/world.hpp"
#include "swarm/mission/referee.hpp"

namespace swarm::sim {

EpisodeResult run_episode(const scenario::Scenario& s, const EpisodeOptions& opts) {
  const field::World world(s.world, s.seed);
  const mission::Referee referee(s.stop, world.field());
  const int n = s.agents.count;
  std::vector<agent::AgentLogic> agents;
  agents.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) agents.emplace_back(agent::config_from_scenario(s, static_cast<msg::AgentId>(i)));

  // The in-memory bus: readings wait per agent for their delivery step; poses of the last step
  // go to every peer.
  std::vector<std::multimap<std::pair<msg::Step, msg::Step>, msg::Reading>> inbox(static_cast<std::size_t>(n));
  std::vector<msg::Pose> poses(static_cast<std::size_t>(n));
  EpisodeResult out;
  if (opts.record_trajectories) out.trajectories.resize(static_cast<std::size_t>(n));

  const auto publish_pose = [&](std::size_t i, const msg::Pose& p) {
    poses[i] = p;
    if (opts.record_trajectories) out.trajectories[i].push_back(p.position);
    const field::Answer a = world.answer(p, static_cast<double>(p.step) * s.clock.dt);
    ++out.readings;
    if (a.dropped) { ++out.dropped; return; }
    msg::Reading r = a.reading;
    r.incarnation = p.incarnation;
    inbox[i].emplace(std::make_pair(r.deliver_step, r.step), r);
  };
  for (std::size_t i = 0; i < agents.size(); ++i) publish_pose(i, agents[i].initial_pose(0.0));

  msg::Step k = 0;
  for (;;) {
    const mission::Verdict v = referee.judge(k, poses);
    if (v.stop) {
      out.steps = k;
      out.converged = v.converged;
      out.reason = v.reason;
      out.final_distance = v.min_distance;
      break;
    }
    ++k;
    const std::vector<msg::Pose> last = poses;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      auto& box = inbox[i];
      while (!box.empty() && box.begin()->first.first < k) {
        agents[i].on_reading(box.begin()->second);
        box.erase(box.begin());
      }
      for (std::size_t j = 0; j < last.size(); ++j)
        if (j != i) agents[i].on_peer_pose(last[j]);
      const agent::StepOutput o = agents[i].act(k, static_cast<double>(k) * s.clock.dt);
      publish_pose(i, o.pose);
    }
  }
  out.final_poses = poses;
  return out;
}

}  // namespace swarm::sim
