#include "swarm/strategies/fish.hpp"

#include <stdexcept>
#include <vector>

namespace swarm::strategies {

const char* to_string(FishDesign d) {
  switch (d) {
    case FishDesign::TwoAgent: return "fish_two";
    case FishDesign::NonRigid: return "fish_nonrigid";
    case FishDesign::Rigid: return "fish_rigid";
  }
  return "unknown";
}

FishController::FishController(FishParams p, int index, int count) : p_(p), index_(index), count_(count) {
  if (count < 2 || index < 0 || index >= count)
    throw std::invalid_argument("fish school: need 0 <= index < count, count >= 2");
  if (p_.design == FishDesign::TwoAgent && count != 2) throw std::invalid_argument("fish_two needs exactly 2 agents");
  if (!(p_.spacing > 0)) throw std::invalid_argument("fish school spacing a must be > 0");
  if (p_.epsilon_back <= 0) p_.epsilon_back = 2.0 * p_.epsilon1;
}

namespace {
Vec2 rot90(const Vec2& v) { return Vec2(-v.y(), v.x()); }
}  // namespace

Vec3 FishController::step(double own_reading, const Vec3& own_position, const FishNeighbours& nb) {
  const Vec2 r = own_position.head<2>();
  const Vec2 left = nb.left ? Vec2(nb.left->head<2>()) : r;
  const Vec2 right = nb.right ? Vec2(nb.right->head<2>()) : r;
  const Vec2 span = right - left;
  if (span.norm() > 1e-12) q_ = span / span.norm();
  const Vec2 qp = rot90(q_);
  const double y = own_reading - p_.y_offset;

  // Parallel term: eq. (55)-(56) / (77), spacing a0_{j,i} = (j - i) a along q.
  Vec2 v_par = Vec2::Zero();
  double perp_feedback = 0.0;
  if (nb.left) {
    v_par += p_.kp * ((left - r).dot(q_) + p_.spacing) * q_;
    perp_feedback += (left - r).dot(qp);
  }
  if (nb.right) {
    v_par += p_.kp * ((right - r).dot(q_) - p_.spacing) * q_;
    perp_feedback += (right - r).dot(qp);
  }

  double speed = p_.k * y + p_.c;                                      // eq. (54)
  if (p_.design == FishDesign::Rigid) speed += p_.kd * perp_feedback;  // eq. (85), b0 = 0
  Vec2 dir = qp;
  if (p_.design == FishDesign::TwoAgent) {
    // Sec. 5.3.1.2: agent 1 (left) decides the circular motion on its own speed.
    if (index_ == 0 && p_.epsilon1 > 0) {
      if (motion_ == FishMotion::Forward && speed < p_.epsilon1)
        motion_ = FishMotion::Circular;
      else if (motion_ == FishMotion::Circular && speed > p_.epsilon_back)
        motion_ = FishMotion::Forward;
    }
    if (index_ == 0 && motion_ == FishMotion::Circular) dir = -qp;  // phi_1 = theta + 3 pi / 2
  }
  Vec2 v = speed * dir + v_par;
  if (p_.max_speed > 0 && v.norm() > p_.max_speed) v *= p_.max_speed / v.norm();
  return Vec3(v.x(), v.y(), 0.0);
}

std::vector<Vec3> fish_line(int count, double spacing, const Vec3& center, const Vec2& q) {
  std::vector<Vec3> out;
  const Vec2 u = q.normalized();
  for (int i = 0; i < count; ++i) {
    const double t = (i - 0.5 * (count - 1)) * spacing;
    out.emplace_back(center.x() + t * u.x(), center.y() + t * u.y(), center.z());
  }
  return out;
}

}  // namespace swarm::strategies
