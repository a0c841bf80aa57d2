// In-process bearings-only tracking episode (thesis Sec. 6.4.5); see episode.hpp.
#include "swarm/tracking/episode.hpp"

#include <cmath>
#include <stdexcept>

#include "swarm/core/random.hpp"

namespace swarm::tracking {

namespace {

constexpr std::uint64_t kBearingStream = 0x4245415249ULL;  // "BEARI"

struct Group {
  std::vector<int> members;
  Vec2 centre;
  BearingEkf ekf{Vec4::Zero(), Mat4::Identity()};
  bool initialised = false;
  MergeCondition merge;
};

Vec4 move_target(const Vec4& s, double turn_rate, double T) {
  Vec4 out = s;
  if (turn_rate == 0.0) {
    out.head<2>() += T * s.tail<2>();
    return out;
  }
  // Coordinated turn: the velocity rotates at turn_rate, the position follows the arc exactly.
  const double w = turn_rate, c = std::cos(w * T), sn = std::sin(w * T);
  const double vx = s[2], vy = s[3];
  out[0] = s[0] + (vx * sn - vy * (1.0 - c)) / w;
  out[1] = s[1] + (vx * (1.0 - c) + vy * sn) / w;
  out[2] = vx * c - vy * sn;
  out[3] = vx * sn + vy * c;
  return out;
}

Vec2 step_towards(const Vec2& from, const Vec2& to, double max_step) {
  const Vec2 d = to - from;
  const double n = d.norm();
  return n <= max_step ? to : Vec2(from + d / n * max_step);
}

}  // namespace

TrackEpisode run_episode(const scenario::Scenario& s, std::uint64_t seed) {
  if (s.strategy.type != "track_bearing")
    throw std::invalid_argument("tracking::run_episode needs strategy type track_bearing, not " + s.strategy.type);
  const scenario::TrackSpec& p = s.strategy.track;
  const double T = s.clock.dt;
  const int n = s.agents.count;
  const auto starts = scenario::start_positions(s, n);
  std::vector<Vec2> agents;
  for (const auto& a : starts) agents.emplace_back(a.head<2>());

  Vec4 target;
  target << p.target.position.x(), p.target.position.y(), p.target.velocity.x(), p.target.velocity.y();
  const double v = (p.speed > 0.0 ? p.speed : target.tail<2>().norm()) * T;  // per step
  const Mat2 m = p.cost_weight * Mat2::Identity();
  const Mat4 f = transition(T);
  const Mat4 q = process_noise(T, p.sigma_v);
  Mat4 p0 = Mat4::Zero();
  p0.diagonal() << p.p0_position, p.p0_position, p.p0_velocity, p.p0_velocity;
  const MergeParams mp{p.memory, p.k1, p.k2, p.as_printed};

  std::vector<Group> groups;
  for (int g = 0; g < n / p.group_size; ++g) {
    Group gr;
    gr.merge = MergeCondition(mp);
    Vec2 c = Vec2::Zero();
    for (int i = 0; i < p.group_size; ++i) {
      gr.members.push_back(g * p.group_size + i);
      c += agents[static_cast<std::size_t>(g * p.group_size + i)];
    }
    gr.centre = c / p.group_size;
    groups.push_back(std::move(gr));
  }

  TrackEpisode out;
  for (std::uint64_t k = 0; k < s.stop.max_steps; ++k) {
    if (k > 0) target = move_target(target, p.target.turn_rate, T);
    // S1: every agent's bearing, eq. (103).
    VecX theta(n);
    for (int i = 0; i < n; ++i) {
      Rng rng(derive_seed(seed, {kBearingStream, static_cast<std::uint64_t>(i), k}));
      theta[i] = wrap_angle(bearing(target.head<2>(), agents[static_cast<std::size_t>(i)]) + p.sigma_w * rng.normal());
    }
    bool merge_now = false;
    for (auto& g : groups) {
      std::vector<Vec2> pos;
      VecX y(static_cast<Eigen::Index>(g.members.size()));
      for (std::size_t j = 0; j < g.members.size(); ++j) {
        pos.push_back(agents[static_cast<std::size_t>(g.members[j])]);
        y[static_cast<Eigen::Index>(j)] = theta[g.members[j]];
      }
      // S2: the EKF (eq. (108)).
      if (!g.initialised) {
        const auto fix = triangulate(pos, y);
        Vec4 s0 = Vec4::Zero();
        s0.head<2>() = fix ? *fix : Vec2(g.centre + 5.0 * Vec2(std::cos(y[0]), std::sin(y[0])));
        g.ekf.reset(s0, p0);
        g.initialised = true;
      } else {
        g.ekf.predict(f, q);
      }
      (void)g.ekf.update(pos, y, p.sigma_w);  // on error the prediction stands
      // S3: cost eq. (117) and motion eq. (119).
      const Vec2 rt = g.ekf.state().head<2>();
      const double cost = tracking_cost(g.centre, rt, m);
      if (p.merge && groups.size() > 1 && g.merge.push(cost)) merge_now = true;  // S4-S7
      g.centre = group_step(g.centre, rt, v);
      const auto slots = formation_slots(rt, g.centre, static_cast<int>(g.members.size()));
      if (slots)
        for (std::size_t j = 0; j < g.members.size(); ++j) {
          auto& a = agents[static_cast<std::size_t>(g.members[j])];
          a = step_towards(a, (*slots)[j], s.agents.max_step);
        }
    }
    if (merge_now) {
      Group all;
      all.merge = MergeCondition(mp);
      all.initialised = true;
      all.ekf = groups.front().ekf;
      Vec2 c = Vec2::Zero();
      for (std::size_t gi = 0; gi < groups.size(); ++gi) {
        if (gi > 0) all.ekf = fuse(all.ekf, groups[gi].ekf);
        c += groups[gi].centre;
        for (int a : groups[gi].members) all.members.push_back(a);
      }
      all.centre = c / static_cast<double>(groups.size());
      groups.clear();
      groups.push_back(std::move(all));
      out.merge_steps.push_back(k);
    }
    TrackStep st;
    st.k = k;
    st.target = target;
    st.agents = agents;
    for (const auto& g : groups) {
      GroupState gs;
      gs.members = g.members;
      gs.centre = g.centre;
      gs.estimate = g.ekf.state();
      gs.covariance = g.ekf.covariance();
      gs.cost = tracking_cost(g.centre, gs.estimate.head<2>(), m);
      gs.distance = (g.centre - target.head<2>()).norm();
      gs.nees = g.ekf.nees(target);
      st.groups.push_back(std::move(gs));
    }
    const GroupState& g0 = st.groups.front();
    out.distance.push_back(g0.distance);
    out.position_error.push_back((g0.estimate.head<2>() - target.head<2>()).norm());
    out.speed_estimate.push_back(g0.estimate.tail<2>().norm());
    out.steps.push_back(std::move(st));
  }
  return out;
}

}  // namespace swarm::tracking
