#pragma once
// Helpers shared by the core tests.
#include <Eigen/Cholesky>
#include <cmath>
#include <utility>

#include "swarm/core/erf.hpp"
#include "swarm/core/random.hpp"
#include "swarm/core/types.hpp"

namespace swarm::test {

// Wilson-Hilferty approximation of the chi-square quantile (accurate to ~1e-3 relative for k >= 100).
inline double chi2_quantile(double k, double u) {
  const double z = swarm::core::normal_quantile(u);
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

// Two-sided band for the average NEES of `runs` independent runs of a `dim`-dimensional error.
inline std::pair<double, double> nees_band(int dim, int runs, double confidence = 0.99) {
  const double k = static_cast<double>(dim) * runs;
  const double a = 0.5 * (1.0 - confidence);
  return {chi2_quantile(k, a) / runs, chi2_quantile(k, 1.0 - a) / runs};
}

template <typename Mat>
bool is_spd(const Mat& m, double sym_tol = 1e-12) {
  if ((m - m.transpose()).norm() > sym_tol * (1.0 + m.norm())) return false;
  Eigen::LLT<Mat> llt(m);
  return llt.info() == Eigen::Success;
}

// A draw from N(0, cov) through the Cholesky factor.
template <typename Vec, typename Mat>
Vec gaussian(Rng& rng, const Mat& cov) {
  Vec z(cov.rows());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = rng.normal();
  return Eigen::LLT<Mat>(cov).matrixL() * z;
}

}  // namespace swarm::test
