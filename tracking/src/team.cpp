// The groups of a tracking swarm (Alg. 6.4.1); see team.hpp.
#include "swarm/tracking/team.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::tracking {

TrackTeam::TrackTeam(const TeamParams& p, const std::vector<Vec2>& starts) : p_(p) {
  if (p.group_size < 2 || p.agents < p.group_size || p.agents % p.group_size != 0)
    throw std::invalid_argument("tracking team: agents (" + std::to_string(p.agents) +
                                ") must be a positive multiple of group_size (" + std::to_string(p.group_size) +
                                " >= 2)");
  if (p.targets < 1 || p.agents / p.group_size < p.targets)
    throw std::invalid_argument("tracking team: " + std::to_string(p.targets) + " targets for " +
                                std::to_string(p.agents / p.group_size) + " groups (every target needs a group)");
  if (static_cast<int>(starts.size()) != p.agents)
    throw std::invalid_argument("tracking team: " + std::to_string(starts.size()) + " start positions for " +
                                std::to_string(p.agents) + " agents");
  if (!(p.dt > 0.0) || !(p.sigma_w > 0.0) || !(p.sigma_v >= 0.0) || !(p.step >= 0.0) || !(p.cost_weight > 0.0) ||
      !(p.p0_position > 0.0) || !(p.p0_velocity > 0.0))
    throw std::invalid_argument("tracking team: dt, sigma_w, cost_weight and P0 must be > 0, sigma_v and step >= 0");
  f_ = transition(p.dt);
  q_ = process_noise(p.dt, p.sigma_v);
  p0_ = Mat4::Zero();
  p0_.diagonal() << p.p0_position, p.p0_position, p.p0_velocity, p.p0_velocity;
  for (int g = 0; g < p.agents / p.group_size; ++g) {
    TeamGroup gr;
    gr.id = next_id_++;
    gr.target = g % p.targets;
    gr.merge = MergeCondition(p.merge_params);
    Vec2 c = Vec2::Zero();
    for (int i = 0; i < p.group_size; ++i) {
      gr.members.push_back(g * p.group_size + i);
      c += starts[static_cast<std::size_t>(g * p.group_size + i)];
    }
    gr.centre = c / p.group_size;
    groups_.push_back(std::move(gr));
  }
}

const TeamGroup& TrackTeam::group_of(int agent) const {
  for (const auto& g : groups_)
    for (int a : g.members)
      if (a == agent) return g;
  throw std::out_of_range("tracking team: agent " + std::to_string(agent) + " is in no group");
}

std::optional<Vec2> TrackTeam::slot_of(int agent) const {
  const TeamGroup& g = group_of(agent);
  for (std::size_t j = 0; j < g.members.size() && j < g.slots.size(); ++j)
    if (g.members[j] == agent) return g.slots[j];
  return std::nullopt;
}

bool TrackTeam::step(const std::vector<TeamBearing>& bearings) {
  ++steps_;
  const Mat2 m = p_.cost_weight * Mat2::Identity();
  due_.clear();
  std::vector<int> groups_of(static_cast<std::size_t>(p_.targets), 0);
  for (const auto& g : groups_) ++groups_of[static_cast<std::size_t>(g.target)];
  for (auto& g : groups_) {
    std::vector<Vec2> pos;
    std::vector<double> ys;
    for (const int a : g.members)
      for (const auto& b : bearings)
        if (b.agent == a && b.target == g.target) {
          pos.push_back(b.position);
          ys.push_back(b.theta);
          break;
        }
    const VecX y = Eigen::Map<const VecX>(ys.data(), static_cast<Eigen::Index>(ys.size()));
    // S2: the EKF (eq. (108)). The first state is the least-squares fix of the first bearings,
    // with zero velocity (or, when they cannot fix it, a point 5 along the first bearing).
    if (!g.initialised && pos.empty()) {  // nothing to start from yet
      g.slots.clear();
      continue;
    }
    if (!g.initialised) {
      const auto fix = triangulate(pos, y);
      Vec4 s0 = Vec4::Zero();
      s0.head<2>() = fix ? *fix : Vec2(g.centre + 5.0 * Vec2(std::cos(y[0]), std::sin(y[0])));
      g.ekf.reset(s0, p0_);
      g.initialised = true;
    } else {
      g.ekf.predict(f_, q_);
    }
    if (!pos.empty()) (void)g.ekf.update(pos, y, p_.sigma_w);  // on error the prediction stands
    // S3: cost eq. (117) and motion eq. (119), then the members' slots (eq. (116)).
    const Vec2 rt = g.ekf.state().head<2>();
    g.cost = tracking_cost(g.centre, rt, m);
    if (p_.merge && groups_of[static_cast<std::size_t>(g.target)] > 1 && g.merge.push(g.cost) &&  // S4-S7
        std::find(due_.begin(), due_.end(), g.target) == due_.end())
      due_.push_back(g.target);
    g.centre = group_step(g.centre, rt, p_.step);
    const auto slots = formation_slots(rt, g.centre, static_cast<int>(g.members.size()));
    if (slots)
      g.slots = *slots;
    else
      g.slots.clear();  // no heading: the members stay this step
  }
  std::sort(due_.begin(), due_.end());
  return !due_.empty();
}

const TeamGroup& TrackTeam::merge(int target) {
  std::vector<std::size_t> of;
  for (std::size_t i = 0; i < groups_.size(); ++i)
    if (groups_[i].target == target) of.push_back(i);
  if (of.size() < 2)
    throw std::logic_error("tracking team: target " + std::to_string(target) + " has " + std::to_string(of.size()) +
                           " group(s); merging needs two");
  TeamGroup all;
  all.id = next_id_++;
  all.target = target;
  all.merge = MergeCondition(p_.merge_params);
  Vec2 c = Vec2::Zero();
  bool any = false;
  for (const std::size_t i : of) {
    const TeamGroup& g = groups_[i];
    if (g.initialised) {
      all.ekf = any ? fuse(all.ekf, g.ekf) : g.ekf;
      any = true;
    }
    c += g.centre;
    for (int a : g.members) all.members.push_back(a);
    for (const auto& s : g.slots) all.slots.push_back(s);  // until the merged group's first step
  }
  all.initialised = any;
  all.centre = c / static_cast<double>(of.size());
  if (all.slots.size() != all.members.size()) all.slots.clear();
  for (auto i = of.rbegin(); std::next(i) != of.rend(); ++i)
    groups_.erase(groups_.begin() + static_cast<std::ptrdiff_t>(*i));
  groups_[of.front()] = std::move(all);
  return groups_[of.front()];
}

}  // namespace swarm::tracking
