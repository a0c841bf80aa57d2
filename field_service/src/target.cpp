#include "swarm/field/target.hpp"

#include <cmath>

namespace swarm::field {

TargetVec target_state(const MovingTarget& m, double t) {
  TargetVec s;
  if (m.turn_rate == 0.0) {
    s << m.position + t * m.velocity, m.velocity;
    return s;
  }
  // Coordinated turn: v(t) = Rot(w t) v(0), r(t) = r(0) + integral of v.
  const double w = m.turn_rate, c = std::cos(w * t), sn = std::sin(w * t);
  const double vx = m.velocity.x(), vy = m.velocity.y();
  s << m.position.x() + (vx * sn - vy * (1.0 - c)) / w, m.position.y() + (vx * (1.0 - c) + vy * sn) / w,
      vx * c - vy * sn, vx * sn + vy * c;
  return s;
}

double wrap_pi(double a) {
  const double r = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return r <= -M_PI ? r + 2.0 * M_PI : r;
}

double bearing_to(const Vec2& to, const Vec2& from) { return std::atan2(to.y() - from.y(), to.x() - from.x()); }

}  // namespace swarm::field
