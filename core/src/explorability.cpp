#include "swarm/core/explorability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "swarm/core/erf.hpp"

namespace swarm::core {
namespace {

// Pr(Z > t) for Z ~ N(0, 2 sigma^2) = erfc(t / (2 sigma)) / 2; sigma = 0 is a step function.
double tail_above(double t, double sigma) {
  if (sigma <= 0.0) return t < 0.0 ? 1.0 : 0.0;
  return 0.5 * std::erfc(t / (2.0 * sigma));
}

Error bad(const std::string& what) { return make_error(ErrorCode::InvalidArgument, what); }

bool valid_p(double p) { return p > 0.0 && p < 1.0; }

}  // namespace

double prob_rise_above(double dz, double eps, double sigma) { return tail_above(eps - dz, sigma); }

double prob_fall_below(double dz, double eps, double sigma) { return tail_above(eps + dz, sigma); }

double prob_within(double dz, double eps, double sigma) {
  // eq. (4) written as 1 - Pr(dY > eps) - Pr(dY < -eps), both tails by erfc.
  return std::max(0.0, 1.0 - prob_rise_above(dz, eps, sigma) - prob_fall_below(dz, eps, sigma));
}

double false_walk_seeking(double dz, double eps, double sigma) {
  // dz > 0: Pr(dY <= eps) = Pr(Z >= dz - eps); dz < 0: Pr(dY >= -eps) = Pr(Z >= |dz| - eps).
  return tail_above(std::fabs(dz) - eps, sigma);
}

double false_walk_strolling(double dz, double eps, double sigma) {
  return prob_rise_above(dz, eps, sigma) + prob_fall_below(dz, eps, sigma);
}

Expected<bool> is_coherent_seeking(double eps_plus, double eps, double sigma, double p) {
  if (!valid_p(p)) return bad("p must be in (0, 1)");
  if (sigma < 0.0) return bad("sigma must be >= 0");
  if (!(eps > 0.0) || !(eps_plus > eps)) return bad("need eps_plus > eps > 0");
  if (sigma == 0.0) return true;
  return sigma < (eps_plus - eps) / (2.0 * erfinv(p));
}

Expected<bool> is_coherent_strolling(double eps0, double eps, double sigma, double p) {
  if (!valid_p(p)) return bad("p must be in (0, 1)");
  if (sigma < 0.0) return bad("sigma must be >= 0");
  if (!(eps > 0.0) || eps0 < 0.0 || !(eps0 < eps)) return bad("need 0 <= eps0 < eps");
  // eq. (6) rewritten: Pr(|dY| <= eps) > (1 + p)/2 at the worst case |dz| = eps0.
  return prob_within(eps0, eps, sigma) > 0.5 * (1.0 + p);
}

double p_sup_gradient(double step, double grad_norm, double eps, double sigma) {
  const double margin = step * grad_norm - eps;
  if (margin <= 0.0) return 0.0;
  if (sigma <= 0.0) return 1.0;
  return std::erf(margin / (2.0 * sigma));
}

double p_sup_level_curve(double eps, double sigma) {
  if (sigma <= 0.0) return eps > 0.0 ? 1.0 : 0.0;
  // 2 erf(x) - 1 = 1 - 2 erfc(x), accurate when erf(x) is close to 1.
  return std::max(0.0, 1.0 - 2.0 * std::erfc(eps / (2.0 * sigma)));
}

Expected<double> max_sigma_seeking(double dz, double eps, double p) {
  if (!valid_p(p)) return bad("p must be in (0, 1)");
  if (!(eps > 0.0)) return bad("eps must be > 0");
  const double margin = std::fabs(dz) - eps;
  if (margin <= 0.0)
    return make_error(ErrorCode::Infeasible, "|dz| <= eps: no noise level makes this seeking step coherent");
  return margin / (2.0 * erfinv(p));  // eq. (5)
}

Expected<double> max_sigma_strolling(double eps0, double eps, double p) {
  if (!valid_p(p)) return bad("p must be in (0, 1)");
  if (!(eps > 0.0) || eps0 < 0.0 || !(eps0 < eps)) return bad("need 0 <= eps0 < eps");
  const double target = 0.5 * (1.0 + p);
  if (eps0 == 0.0) return eps / (2.0 * erfinv(target));
  // prob_within(eps0, eps, sigma) decreases from 1 (sigma -> 0) to 0: bisection.
  double lo = 0.0;
  double hi = eps / (2.0 * erfinv(target));  // the eps0 = 0 answer bounds it from above
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (prob_within(eps0, eps, mid) > target ? lo : hi) = mid;
  }
  return lo;
}

Expected<double> min_step_seeking(double grad_norm, double eps, double sigma, double p) {
  if (!valid_p(p)) return bad("p must be in (0, 1)");
  if (sigma < 0.0) return bad("sigma must be >= 0");
  if (!(grad_norm > 0.0)) return make_error(ErrorCode::Infeasible, "zero gradient: no seeking step exists");
  return (eps + 2.0 * sigma * erfinv(p)) / grad_norm;
}

Expected<double> min_resolution_strolling(double sigma, double p) {
  if (!valid_p(p)) return bad("p must be in (0, 1)");
  if (sigma < 0.0) return bad("sigma must be >= 0");
  return 2.0 * sigma * erfinv(0.5 * (1.0 + p));
}

}  // namespace swarm::core
