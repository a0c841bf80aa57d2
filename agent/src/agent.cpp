#include "swarm/agent/agent.hpp"

#include <cmath>
#include <stdexcept>

namespace swarm::agent {
namespace {
constexpr std::uint64_t kPerturbationStream = 0xA6E47;
}

std::optional<Vec3> gradient_from_three(const Vec3& r0, double y0, const Vec3& r1, double y1,
                                        const Vec3& r2, double y2, double singular_tol) {
  // eq. (50)-(51): [r0 - r1; r1 - r2] g = [y0 - y1; y1 - y2]. In 3D the two moves span a plane;
  // we solve in that plane (minimum-norm solution), which is what two readings can tell.
  const Vec3 d1 = r0 - r1;
  const Vec3 d2 = r1 - r2;
  const double n1 = d1.norm(), n2 = d2.norm();
  if (n1 == 0.0 || n2 == 0.0) return std::nullopt;
  const double cross = d1.cross(d2).norm();  // |det R| in 2D
  if (cross < singular_tol * n1 * n2) return std::nullopt;
  Eigen::Matrix<double, 2, 3> R;
  R.row(0) = d1.transpose();
  R.row(1) = d2.transpose();
  const Eigen::Vector2d dy(y0 - y1, y1 - y2);
  // g = R^T (R R^T)^-1 dy; R R^T is 2x2 SPD when the moves are not parallel.
  const Eigen::Matrix2d RRt = R * R.transpose();
  const Eigen::Vector2d lambda = RRt.ldlt().solve(dy);
  return Vec3(R.transpose() * lambda);
}

Vec3 gradient_along_move(const Vec3& r0, double y0, const Vec3& r1, double y1) {
  const Vec3 d = r0 - r1;
  const double n2 = d.squaredNorm();
  if (n2 == 0.0) return Vec3::Zero();
  return (y0 - y1) / n2 * d;  // eq. (52), first term
}

AgentLogic::AgentLogic(const AgentConfig& cfg)
    : cfg_(cfg), rng_(derive_seed(cfg.seed, {cfg.id, cfg.incarnation, kPerturbationStream})) {
  if (cfg.dims != 2 && cfg.dims != 3) throw std::invalid_argument("AgentConfig.dims must be 2 or 3");
  if (!(cfg.max_step > 0.0)) throw std::invalid_argument("AgentConfig.max_step must be > 0");
  if (!(cfg.gradient.step > 0.0)) throw std::invalid_argument("gradient step (delta_1) must be > 0");
  if (!(cfg.dt > 0.0)) throw std::invalid_argument("AgentConfig.dt must be > 0");
  pose_.agent_id = cfg.id;
  pose_.incarnation = cfg.incarnation;
  pose_.step = 0;
  pose_.position = cfg.start;
  if (cfg.dims == 2) pose_.position.z() = 0.0;
  pose_.mode = msg::Mode::Individual;
}

msg::Pose AgentLogic::initial_pose(double time_s) const {
  msg::Pose p = pose_;
  p.step = 0;
  p.time_s = time_s;
  return p;
}

void AgentLogic::on_reading(const msg::Reading& r) {
  if (r.agent_id != cfg_.id || r.incarnation != cfg_.incarnation || r.dropped) return;
  if (!history_.empty() && r.step <= history_.back().step) return;  // stale or duplicate
  history_.push_back(Sample{r.step, r.position, r.value});
  while (history_.size() > 3) history_.pop_front();
  msg::Measurement m;
  m.agent_id = cfg_.id;
  m.step = r.step;
  m.position = r.position;
  m.value = r.value;
  m.group_id = pose_.group_id;
  pending_.push_back(std::move(m));
}

void AgentLogic::on_peer_pose(const msg::Pose&) {}
void AgentLogic::on_peer_measurement(const msg::Measurement&) {}

Vec3 AgentLogic::estimate_gradient() {
  const auto perturb = [&]() {
    Vec3 d(rng_.normal(), rng_.normal(), cfg_.dims == 3 ? rng_.normal() : 0.0);
    return Vec3(cfg_.gradient.perturbation * d);
  };
  const std::size_t n = history_.size();
  if (n >= 3) {
    const auto& a = history_[n - 1];
    const auto& b = history_[n - 2];
    const auto& c = history_[n - 3];
    if (auto g = gradient_from_three(a.position, a.value, b.position, b.value, c.position, c.value,
                                     cfg_.gradient.singular_tol))
      return *g;
  }
  if (n >= 2) {
    // eq. (52): R singular (or only two readings): derivative along the move plus a perturbation
    // that bends the path so that eq. (50)-(51) become solvable again.
    const auto& a = history_[n - 1];
    const auto& b = history_[n - 2];
    return gradient_along_move(a.position, a.value, b.position, b.value) + perturb();
  }
  return Vec3::Zero();
}

Vec3 AgentLogic::limit_motion(const Vec3& move) {
  Vec3 m = move;
  if (cfg_.dims == 2) m.z() = 0.0;
  const double len = m.norm();
  if (len > cfg_.max_step) m *= cfg_.max_step / len;
  if (cfg_.motion == Motion::Unicycle && m.norm() > 0.0 && cfg_.max_turn_rate > 0.0) {
    // Unicycle: the heading turns by at most max_turn_rate per step; the agent moves along it.
    const double want = std::atan2(m.y(), m.x());
    double turn = std::remainder(want - pose_.heading, 2.0 * M_PI);
    turn = std::clamp(turn, -cfg_.max_turn_rate, cfg_.max_turn_rate);
    const double heading = pose_.heading + turn;
    const double len2 = m.head<2>().norm() * std::max(0.0, std::cos(want - heading));
    m.x() = len2 * std::cos(heading);
    m.y() = len2 * std::sin(heading);
  }
  return m;
}

StepOutput AgentLogic::act(msg::Step k, double time_s) {
  StepOutput out;
  Vec3 move = Vec3::Zero();
  const Vec3 g = estimate_gradient();
  if (history_.size() >= 2 && g.norm() > 0.0) {
    last_gradient_ = g;
    move = -cfg_.gradient.step * g / g.norm();  // eq. (49)
  } else {
    // Fewer than two readings: no gradient yet. Take an exploratory step in a seeded random
    // direction so that the next readings span a direction.
    Vec3 d(rng_.normal(), rng_.normal(), cfg_.dims == 3 ? rng_.normal() : 0.0);
    if (d.norm() > 0.0) move = cfg_.gradient.step * d / d.norm();
  }
  move = limit_motion(move);
  pose_.step = k;
  pose_.time_s = time_s;
  pose_.position += move;
  pose_.velocity = move / cfg_.dt;
  if (move.head<2>().norm() > 0.0) pose_.heading = std::atan2(move.y(), move.x());
  out.pose = pose_;
  out.measurements = std::move(pending_);
  pending_.clear();
  return out;
}

}  // namespace swarm::agent
