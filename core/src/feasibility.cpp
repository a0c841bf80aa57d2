#include "swarm/core/feasibility.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace swarm::core {
namespace {

Error bad(const std::string& what) { return make_error(ErrorCode::InvalidArgument, what); }

MatX sym(const MatX& m) { return 0.5 * (m + m.transpose()); }

// Inverse of an SPD matrix by Cholesky, or nothing if it is not PD.
bool spd_inv(const MatX& m, MatX& out) {
  Eigen::LLT<MatX> llt(m);
  if (llt.info() != Eigen::Success || !m.allFinite()) return false;
  out = sym(llt.solve(MatX::Identity(m.rows(), m.cols())));
  return out.allFinite();
}

// Symmetric PD square root through the eigen-decomposition.
MatX spd_sqrt(const MatX& m) {
  Eigen::SelfAdjointEigenSolver<MatX> es(sym(m));
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

// C^T W^-1 C by an LDLT solve.
bool information_matrix(const MatX& c, const MatX& w, MatX& g) {
  Eigen::LDLT<MatX> ldlt(w);
  if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) return false;
  g = sym(c.transpose() * ldlt.solve(c));
  return true;
}

bool converged(const MatX& next, const MatX& prev, double tol) {
  return (next - prev).norm() <= tol * std::max(prev.norm(), std::numeric_limits<double>::min());
}

Status check_model(const MatX& a, const MatX& c, const MatX& v, const MatX& w) {
  const auto n = a.rows();
  if (a.cols() != n || c.cols() != n || v.rows() != n || v.cols() != n || w.rows() != c.rows() || w.cols() != c.rows())
    return bad("inconsistent sizes of A, C, V, W");
  return ok_status();
}

}  // namespace

MatX observation_matrix_from_offsets(const MatX& offsets) {
  MatX c(offsets.cols(), offsets.rows() + 1);
  c.col(0).setOnes();
  c.rightCols(offsets.rows()) = offsets.transpose();
  return c;
}

Expected<SteadyState> kalman_steady_state(const MatX& a, const MatX& c, const MatX& v, const MatX& w,
                                          const RiccatiOptions& opt) {
  if (auto st = check_model(a, c, v, w); !st) return st.error();
  MatX g;
  if (!information_matrix(c, w, g)) return make_error(ErrorCode::NotPositiveDefinite, "W is not positive definite");
  MatX prior = v;
  MatX pinv, post;
  for (int k = 1; k <= opt.max_iterations; ++k) {
    if (!spd_inv(prior, pinv) || !spd_inv(pinv + g, post))
      return make_error(ErrorCode::NotPositiveDefinite, "Riccati iterate lost positive definiteness");
    MatX next = sym(a * post * a.transpose() + v);  // eq. (42): P(-) = A P(+) A^T + V
    if (!next.allFinite() || next.norm() > 1e300)
      return make_error(ErrorCode::NotConverged, "Riccati iteration diverges (unobservable or unstable)");
    const bool done = converged(next, prior, opt.rel_tol);
    prior = std::move(next);
    if (done) {
      spd_inv(prior, pinv);
      spd_inv(pinv + g, post);
      return SteadyState{prior, post, k};
    }
  }
  return make_error(ErrorCode::NotConverged,
                    "Riccati iteration did not converge within the budget "
                    "(is the formation observable: >= n + 1 agents, not collinear?)");
}

Expected<SteadyState> kalman_steady_state_closed_form(const MatX& c, double v, double w) {
  if (!(v > 0.0) || !(w > 0.0)) return bad("v and w must be > 0");
  const MatX ctc = c.transpose() * c;
  MatX ctc_inv;
  if (!spd_inv(ctc, ctc_inv))
    return make_error(ErrorCode::NotObservable, "C^T C is singular: too few or collinear agents");
  const auto n = c.cols();
  const MatX x = w * ctc_inv;
  const MatX eye = MatX::Identity(n, n);
  MatX prior = 0.5 * (v * eye + spd_sqrt(v * v * eye + 4.0 * v * x));
  MatX post = sym(prior - v * eye);
  return SteadyState{sym(prior), post, 0};
}

Expected<DiagonalSteadyState> kalman_steady_state_symmetric(int n_agents, double radius, double sigma_v, double sigma_w,
                                                            int dims) {
  if (n_agents < 1) return bad("N must be >= 1");
  if (!(radius > 0.0)) return bad("radius must be > 0");
  if (!(sigma_v > 0.0) || !(sigma_w > 0.0)) return bad("sigma_v and sigma_w must be > 0");
  if (dims != 2 && dims != 3) return bad("dims must be 2 or 3");
  const double n = n_agents;
  const double s2 = sigma_v * sigma_v, s3 = sigma_w * sigma_w;
  // Diagonal of C^T C: N, then the second moment a^2 N / dims per axis (a^2 N / 2 in 2D).
  DiagonalSteadyState out{VecX(dims + 1), VecX(dims + 1)};
  for (int i = 0; i <= dims; ++i) {
    const double moment = i == 0 ? n : radius * radius * n / dims;
    const double x = s3 / moment;  // X = w (C^T C)^-1
    // eq. (43), corrected: P(+) = -s2^2/2 + (s2/2) sqrt(s2^2 + 4 x)
    out.posterior(i) = -0.5 * s2 + 0.5 * sigma_v * std::sqrt(s2 + 4.0 * x);
    out.prior(i) = out.posterior(i) + s2;
  }
  return out;
}

VecX kalman_posterior_as_printed(int n_agents, double radius, double sigma_v, double sigma_w) {
  const double n = n_agents, s2 = sigma_v * sigma_v, s3 = sigma_w * sigma_w;
  VecX p(3);
  p(0) = -0.5 * s2 + 0.5 * sigma_v * std::sqrt(s3 + 4.0 * s3 / n);
  p(1) = p(2) = -0.5 * s2 + 0.5 * sigma_v * std::sqrt(s2 + 8.0 * s3 / (radius * radius * n));
  return p;
}

HinfRecursion hinf_riccati(const MatX& a, const MatX& c, const MatX& q, const MatX& v, const MatX& w, double gamma,
                           const MatX& p0, const RiccatiOptions& opt) {
  HinfRecursion r;
  r.p = p0;
  MatX g;
  if (!check_model(a, c, v, w) || !information_matrix(c, w, g) || !(gamma > 0.0)) {
    r.failed_at = 0;
    return r;
  }
  const MatX qg = q / (gamma * gamma);
  const double blowup = 1e12 * (1.0 + p0.norm() + v.norm());
  MatX pinv;
  for (int k = 0; k < opt.max_iterations; ++k) {
    // eq. (17): S_k = P_k^-1 - Q/gamma^2 + C^T W^-1 C; eq. (19): S_k > 0.
    if (!spd_inv(r.p, pinv) || !spd_inv(pinv - qg + g, r.s_inv)) {
      r.failed_at = k;
      r.iterations = k;
      return r;
    }
    MatX next = sym(a * r.s_inv * a.transpose() + v);  // eq. (16)
    r.iterations = k + 1;
    if (!next.allFinite() || next.norm() > blowup) {
      r.failed_at = k + 1;  // P_k unbounded: no steady state at this gamma
      r.p = next;
      return r;
    }
    const bool done = converged(next, r.p, opt.rel_tol);
    r.p = std::move(next);
    if (done) {
      r.converged = true;
      r.feasible = true;
      return r;
    }
  }
  return r;
}

Expected<MatX> hinf_steady_state_closed_form(const MatX& c, double q, double v, double w, double gamma) {
  if (!(v > 0.0) || !(w > 0.0) || q < 0.0 || !(gamma > 0.0)) return bad("need v, w, gamma > 0 and q >= 0");
  const auto n = c.cols();
  const MatX eye = MatX::Identity(n, n);
  const MatX xinv = sym(c.transpose() * c / w - q / (gamma * gamma) * eye);
  MatX x;
  if (!spd_inv(xinv, x))
    return make_error(ErrorCode::Infeasible,
                      "X^-1 = C^T C / w - q / gamma^2 I is not positive definite (gamma too small)");
  return MatX(sym(0.5 * (v * eye + spd_sqrt(v * v * eye + 4.0 * v * x))));
}

Expected<VecX> hinf_steady_state_symmetric(int n_agents, double radius, double q, double v, double w, double gamma) {
  if (n_agents < 1) return bad("N must be >= 1");
  if (!(radius > 0.0) || !(v > 0.0) || !(w > 0.0) || q < 0.0 || !(gamma > 0.0))
    return bad("need radius, v, w, gamma > 0 and q >= 0");
  const double n = n_agents, g2 = gamma * gamma, a2 = radius * radius;
  const double d0 = g2 * n - q * w;             // eq. (32), first entry: gamma^2 N / w - q over w
  const double d1 = a2 * g2 * n - 2.0 * q * w;  // eq. (32), corrected: a^2 (not a)
  if (!(d0 > 0.0) || !(d1 > 0.0)) return make_error(ErrorCode::Infeasible, "gamma below the bound of eq. (31)");
  const double sv = std::sqrt(v);
  VecX p(3);
  p(0) = 0.5 * (sv * std::sqrt(v + 4.0 * g2 * w / d0) + v);
  p(1) = p(2) = 0.5 * (sv * std::sqrt(v + 8.0 * g2 * w / d1) + v);
  return p;
}

Expected<double> gamma_bound_arbitrary(const MatX& offsets, double q, double w) {
  const auto dims = offsets.rows();
  if (dims != 2 && dims != 3) return bad("offsets must have 2 or 3 rows");
  if (q < 0.0 || !(w > 0.0)) return bad("need q >= 0 and w > 0");
  const double n = static_cast<double>(offsets.cols());
  const VecX s = offsets.rowwise().sum();        // sum_i d_i
  const MatX m = offsets * offsets.transpose();  // sum_i d_i d_i^T
  double worst = 0.0;
  // Row 0 of X^-1 (eq. (28)): N - sum_j |sum_i d_ij| > q w / gamma^2.
  double denom = n - s.cwiseAbs().sum();
  if (!(denom > 0.0))
    return make_error(ErrorCode::Infeasible,
                      "eq. (29): N <= sum_j |sum_i d_ij|; diagonal dominance fails for every gamma");
  worst = std::max(worst, q * w / denom);
  // Rows j (eq. (27)): sum_i d_ij^2 - |sum_i d_ij| - sum_{l != j} |sum_i d_ij d_il| > q w / gamma^2.
  for (Eigen::Index j = 0; j < dims; ++j) {
    double off = std::fabs(s(j));
    for (Eigen::Index l = 0; l < dims; ++l)
      if (l != j) off += std::fabs(m(j, l));
    denom = m(j, j) - off;
    if (!(denom > 0.0))
      return make_error(
          ErrorCode::Infeasible,
          "eq. (30): a row of X^-1 is not diagonally dominant for any gamma (formation too small or skewed)");
    worst = std::max(worst, q * w / denom);
  }
  return std::sqrt(worst);
}

Expected<double> gamma_bound_symmetric(int n_agents, double radius, double q, double w) {
  if (n_agents < 1) return bad("N must be >= 1");
  if (!(radius > 0.0) || q < 0.0 || !(w > 0.0)) return bad("need radius, w > 0 and q >= 0");
  const double n = n_agents;
  // eq. (31), corrected second moment a^2 N / 2.
  return std::sqrt(std::max(q * w / n, 2.0 * q * w / (radius * radius * n)));
}

Expected<double> gamma_bound_eigen(const MatX& c, double q, double w) {
  if (q < 0.0 || !(w > 0.0)) return bad("need q >= 0 and w > 0");
  Eigen::SelfAdjointEigenSolver<MatX> es(c.transpose() * c, Eigen::EigenvaluesOnly);
  const double lmin = es.eigenvalues()(0);
  if (!(lmin > 1e-14 * std::max(1.0, es.eigenvalues().maxCoeff())))
    return make_error(ErrorCode::NotObservable, "C^T C is singular: too few or collinear agents");
  return std::sqrt(q * w / lmin);
}

Expected<double> gamma_threshold(const MatX& a, const MatX& c, const MatX& q, const MatX& v, const MatX& w,
                                 const MatX& p0, const GammaThresholdOptions& opt) {
  if (auto st = check_model(a, c, v, w); !st) return st.error();
  auto feasible = [&](double g) { return hinf_riccati(a, c, q, v, w, g, p0, opt.riccati).feasible; };
  double hi = 1.0;
  int guard = 0;
  while (!feasible(hi)) {
    hi *= 2.0;
    if (++guard > 200)
      return make_error(ErrorCode::Infeasible,
                        "no gamma makes the recursion (16)-(19) feasible (Kalman limit diverges)");
  }
  double lo = hi / 2.0;
  guard = 0;
  while (feasible(lo)) {
    hi = lo;
    lo /= 2.0;
    if (++guard > 1000) return 0.0;  // feasible for every gamma > 0 (e.g. Q = 0)
  }
  while (hi - lo > opt.rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace swarm::core
