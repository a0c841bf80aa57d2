// The steering law of thesis Sec. 7.1.2, eq. (130), and the frame dynamics of eq. (121).
#include <cmath>

#include <Eigen/Geometry>

#include "swarm/surface/surface.hpp"

namespace swarm::surface {

Expected<SteeringControl> steering_control(const SteeringInput& in) {
  const Vec3& x1 = in.curve.a;
  const Vec3& x2 = in.curve.b;
  const Vec3& n = in.curve.c;
  const Vec3& X1 = in.natural.a;
  const Vec3& X2 = in.natural.b;
  const Vec3& Nc = in.natural.c;
  const double c = x1.dot(X1);
  if (!(c > 0.0))
    return make_error(ErrorCode::InvalidArgument,
                      "eq. (130) needs x1 . X1 > 0 (the Lyapunov function (128) is -ln(x1 . X1))");
  // a1 = mu, a2 = alpha kappa_g / (x1 . X1), a3 = alpha kappa_n / (x1 . X1) - f |grad z|.
  const double a1 = in.mu;
  const double a2 = in.alpha * in.kappa_g / c;
  const double a3 = in.alpha * in.kappa_n / c - in.f * in.grad_norm;
  SteeringControl out;
  out.u = a1 * x1.dot(Nc) + a2 * x2.dot(Nc) + a3 * n.dot(Nc);  // eq. (130)
  out.v = a1 * x1.dot(X2) + a2 * x2.dot(X2) + a3 * n.dot(X2);
  return out;
}

void advance(Vec3& r, Frame& natural, const SteeringControl& c, double ds) {
  r += ds * natural.a;
  const Vec3 omega = -c.u * natural.b + c.v * natural.c;  // X1' = u N_c + v X2, X2' = -v X1, N_c' = -u X1
  const double angle = omega.norm() * ds;
  if (angle < 1e-15) return;
  const Eigen::AngleAxisd rot(angle, omega.normalized());
  natural.a = (rot * natural.a).normalized();
  natural.b = (rot * natural.b);
  natural.b = (natural.b - natural.b.dot(natural.a) * natural.a).normalized();
  natural.c = natural.a.cross(natural.b);
}

}  // namespace swarm::surface
