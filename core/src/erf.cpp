#include "swarm/core/erf.hpp"

#include <cmath>
#include <limits>

namespace swarm::core {
namespace {

constexpr double kTwoOverSqrtPi = 1.12837916709551257390;  // 2 / sqrt(pi)
constexpr double kSqrtPi = 1.77245385090551602730;

// Giles, "Approximating the erfinv function" (GPU Gems 9), single-precision branch.
// w = -log((1 - x)(1 + x)) is passed in so callers can form it without cancellation.
double giles_initial(double x, double w) {
  double p;
  if (w < 5.0) {
    w -= 2.5;
    p = 2.81022636e-08;
    p = 3.43273939e-07 + p * w;
    p = -3.5233877e-06 + p * w;
    p = -4.39150654e-06 + p * w;
    p = 0.00021858087 + p * w;
    p = -0.00125372503 + p * w;
    p = -0.00417768164 + p * w;
    p = 0.246640727 + p * w;
    p = 1.50140941 + p * w;
  } else {
    w = std::sqrt(w) - 3.0;
    p = -0.000200214257;
    p = 0.000100950558 + p * w;
    p = 0.00134934322 + p * w;
    p = -0.00367342844 + p * w;
    p = 0.00573950773 + p * w;
    p = -0.0076224613 + p * w;
    p = 0.00943887047 + p * w;
    p = 1.00167406 + p * w;
    p = 2.83297682 + p * w;
  }
  return p * x;
}

// log(erfc(x)) for x >= 0, with the asymptotic series where erfc underflows.
double log_erfc(double x) {
  if (x < 26.0) return std::log(std::erfc(x));
  const double t = 1.0 / (2.0 * x * x);
  // erfc(x) ~ exp(-x^2) / (x sqrt(pi)) * (1 - t + 3 t^2 - 15 t^3 + 105 t^4)
  const double series = 1.0 - t + 3.0 * t * t - 15.0 * t * t * t + 105.0 * t * t * t * t;
  return -x * x - std::log(x * kSqrtPi) + std::log(series);
}

// erfc^-1 on (0, 0.5]: the root x >= ~0.48 of log erfc(x) = log q, by Newton steps.
double erfcinv_small(double q) {
  const double w = -std::log(q) - std::log(2.0 - q);  // -log(q (2 - q)), no cancellation
  double x;
  if (w < 36.0) {
    x = giles_initial(1.0, w);  // p(w) * x with x = 1 - q ~ 1
    x *= (1.0 - q);
  } else {
    // Asymptotic start: x^2 ~ -log(q) - log(x sqrt(pi)).
    x = std::sqrt(-std::log(q));
    for (int i = 0; i < 4; ++i) x = std::sqrt(std::max(1e-300, -std::log(q) - std::log(x * kSqrtPi)));
  }
  const double target = std::log(q);
  for (int i = 0; i < 100; ++i) {
    const double le = log_erfc(x);
    const double g = le - target;
    // d/dx log erfc(x) = -(2/sqrt(pi)) exp(-x^2) / erfc(x)
    const double dg = -kTwoOverSqrtPi * std::exp(-x * x - le);
    const double dx = g / dg;
    x -= dx;
    if (std::fabs(dx) <= 1e-16 * std::fabs(x)) break;
  }
  return x;
}

// erf^-1 on |y| < 0.5 by Halley steps on erf.
double erfinv_central(double y) {
  const double w = -std::log1p(-y * y);
  double x = giles_initial(y, w);
  for (int i = 0; i < 20; ++i) {
    const double f = std::erf(x) - y;
    const double df = kTwoOverSqrtPi * std::exp(-x * x);
    // Halley: f'' = -2 x f'
    const double dx = f / (df * (1.0 + x * f / df));
    x -= dx;
    if (std::fabs(dx) <= 1e-17 + 1e-16 * std::fabs(x)) break;
  }
  return x;
}

}  // namespace

double erfcinv(double q) {
  if (std::isnan(q) || q < 0.0 || q > 2.0) return std::numeric_limits<double>::quiet_NaN();
  if (q == 0.0) return std::numeric_limits<double>::infinity();
  if (q == 2.0) return -std::numeric_limits<double>::infinity();
  if (q > 1.0) return -erfcinv(2.0 - q);        // erfc(-x) = 2 - erfc(x); 2 - q is exact here
  if (q > 0.5) return erfinv_central(1.0 - q);  // 1 - q is exact (Sterbenz)
  return erfcinv_small(q);
}

double erfinv(double y) {
  if (std::isnan(y) || y < -1.0 || y > 1.0) return std::numeric_limits<double>::quiet_NaN();
  if (y == 1.0) return std::numeric_limits<double>::infinity();
  if (y == -1.0) return -std::numeric_limits<double>::infinity();
  const double a = std::fabs(y);
  if (a < 0.5) return erfinv_central(y);
  const double x = erfcinv_small(1.0 - a);  // 1 - |y| is exact for |y| >= 0.5
  return y < 0.0 ? -x : x;
}

double normal_quantile(double u) {
  if (std::isnan(u) || u < 0.0 || u > 1.0) return std::numeric_limits<double>::quiet_NaN();
  // Phi^-1(u) = -sqrt(2) erfc^-1(2u)
  return -1.41421356237309504880 * erfcinv(2.0 * u);
}

}  // namespace swarm::core
