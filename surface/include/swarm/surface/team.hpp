#pragma once
// The formation of a 3D level-surface curve tracking swarm (thesis Sec. 7.4), pure and
// deterministic: one step of the mission as a state machine fed the readings of one step. The
// in-process episode (episode.hpp) runs it, and it is the piece an agent process would run on
// its peers' readings (every agent keeping the same team, as tracking::TrackTeam does).
//
// Per step k: formation() says where the N agents are (the Fig. 38 layout about the centre r_c,
// in the world axes at k = 0, then turned `orientation` from the estimated principal direction
// about the filter's normal, on alternate sides on even and odd steps); step(y) takes their
// readings there and runs the 3D cooperative Kalman filter (eq. (42)), the curvature fit and
// Alg. 7.2.1, Alg. 7.2.3, eq. (151)-(154) and the steering law eq. (130), which moves r_c
// `speed` along the centre's frame. See episode.hpp for the fit and why it has a tilt term.
#include <cstdint>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/kalman.hpp"
#include "swarm/field/noise.hpp"
#include "swarm/surface/surface.hpp"

namespace swarm::surface {

// What the last step estimated (at the centre where its readings were taken).
struct SurfaceRecord {
  std::uint64_t k = 0;
  Vec3 centre = Vec3::Zero();
  std::vector<Vec3> agents;                                  // where the readings were taken
  double estimated_value = 0.0;                              // the filter's z at r_c
  Vec3 gradient = Vec3::Zero();                              // the filter's grad z at r_c
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  // the filter's P of [z, grad z]
  Mat3 hessian = Mat3::Zero();                               // eq. (151)-(154), the next step's filter input
  Vec3 normal = Vec3::UnitZ();                               // the filter's n = grad z / |grad z|
  Vec3 x1 = Vec3::UnitX();                                   // the estimated principal direction of kappa^1
  double kappa1 = 0.0, kappa2 = 0.0, kappa_g = 0.0;
};

class SurfaceTeam {
 public:
  // n agents, the centre's start, and the noise model (the filter's W when spec.w is 0). Throws
  // std::invalid_argument when the layout is refused (N < 6, N = 7 symmetric: the fig38_layout
  // error's message).
  SurfaceTeam(const scenario::SurfaceCurveSpec& spec, int n, const Vec3& centre, const field::NoiseSpec& noise);

  // Where each agent takes its reading of the current step.
  const std::vector<Vec3>& formation() const { return pos_; }
  // The current step with y[i] = agent i's reading at formation()[i]; then the next step's
  // formation. Throws std::invalid_argument when y has not one value per agent.
  void step(const VecX& y);

  const SurfaceRecord& last() const { return last_; }
  std::uint64_t k() const { return k_; }  // the step formation() is for

 private:
  void top_of_step();  // the formation's frame for step k_
  std::vector<Vec3> place(const Vec3& c, const Vec3& e1, const Vec3& e2, const Vec3& e3) const;
  VecX variances(const VecX& y) const;

  scenario::SurfaceCurveSpec p_;
  int n_, m_;
  std::vector<Vec3> layout_;
  field::NoiseModel noise_;
  std::uint64_t k_ = 0;

  Vec3 rc_;
  std::vector<Vec3> pos_;
  core::Model3::Points pts_;
  std::optional<core::CooperativeKalman<3>> kf_;
  Vec3 nhat_ = Vec3::UnitZ();
  Frame nat_;
  Vec3 x1_ = Vec3::UnitX();
  Mat3 hess_ = Mat3::Zero();
  // The curvature fit [a, b, c0, c1, c2] (see step()) and its covariance.
  Eigen::Matrix<double, 5, 1> fit_ = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::Matrix<double, 5, 5> fit_cov_ = 1e6 * Eigen::Matrix<double, 5, 5>::Identity();
  // The level z(r_c) of Gamma(r_c): the centre agent's readings along its path (see step()).
  double level_ = 0.0, level_var_ = -1.0;  // level_var_ < 0: no reading yet
  Vec3 level_grad_ = Vec3::Zero();         // the filter's gradient of the previous step
  Vec3 ref1_ = Vec3::Zero();
  std::vector<double> slot_angle_, slot_radius_;
  struct Smoother {
    double value = 0.0;
    std::uint64_t count = 0;
    double push(double x, double beta);
  };
  Smoother h33s_, dgs_, kgs_;
  double last_grad_ = 0.0;
  std::vector<Vec3> history_;  // r_{c,k-2}, r_{c,k-1}, r_{c,k}
  double kappa_g_ = 0.0;
  // The frame of the current step (top_of_step).
  Vec3 x2e_ = Vec3::UnitY(), e1_ = Vec3::UnitX(), e2_ = Vec3::UnitY(), prev_rc_ = Vec3::Zero();
  int parity_ = 0;
  double orient_ = 0.0;
  SurfaceRecord last_;
};

}  // namespace swarm::surface
