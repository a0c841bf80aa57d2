#pragma once
// Bearings-only target tracking (thesis Sec. 6.4), pure: inputs in, outputs out.
//
// The target state is s = [x_T, y_T, xdot_T, ydot_T] (Sec. 6.4.1). Angles are radians; a bearing
// is the direction from an agent to the target, atan2(y_T - y_i, x_T - x_i) (eq. (103) writes
// arctan of the quotient, which loses the quadrant: atan2 is what the geometry of Fig. 28 means).
// Innovations are wrapped to (-pi, pi].
#include <cstdint>
#include <deque>
#include <vector>

#include "swarm/core/expected.hpp"
#include "swarm/core/types.hpp"

namespace swarm::tracking {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using MatX4 = Eigen::Matrix<double, Eigen::Dynamic, 4>;

// Wrap an angle to (-pi, pi].
double wrap_angle(double a);

// eq. (103) without noise: the bearing from `agent` to `target`.
double bearing(const Vec2& target, const Vec2& agent);
// eq. (104): h(s), one bearing per agent.
VecX bearings(const Vec4& s, const std::vector<Vec2>& agents);
// eq. (107): the Jacobian of h at s, row i = [-(y_T-y_i)/d_i^2, (x_T-x_i)/d_i^2, 0, 0].
MatX4 bearing_jacobian(const Vec4& s, const std::vector<Vec2>& agents);

// eq. (106): F of the constant-velocity model with sampling time T.
Mat4 transition(double T);
// Q of eq. (106). The thesis gives sigma_v only; we read it as the standard deviation of a
// piecewise-constant white acceleration: Q = sigma_v^2 G G^T, G = [T^2/2 I; T I].
Mat4 process_noise(double T, double sigma_v);

// Position fix from bearings alone: least-squares intersection of the bearing lines
// (sum n_i n_i^T) p = sum n_i n_i^T r_i, n_i = (-sin theta_i, cos theta_i). Singular when all lines
// are parallel (fewer than 2 agents, or the target on the agents' common line).
Expected<Vec2> triangulate(const std::vector<Vec2>& agents, const VecX& theta);

// The EKF of eq. (108) with R = sigma_w^2 I (eq. (105)).
class BearingEkf {
 public:
  BearingEkf(const Vec4& s0, const Mat4& p0) : s_(s0), p_(p0) {}
  // eq. (108), first two lines.
  void predict(const Mat4& f, const Mat4& q);
  // eq. (108), last three lines, with the innovation y - h(s^-) wrapped to (-pi, pi]. The gain
  // is computed with an LDLT solve of S = H P^- H^T + R; P = (I - K H) P^- (I - K H)^T + K R K^T
  // (Joseph form: equal to the printed (I - K H) P^- in exact arithmetic, and stays symmetric PD).
  // On error (S not positive definite, a target on an agent) nothing changes.
  Status update(const std::vector<Vec2>& agents, const VecX& y, double sigma_w);
  const Vec4& state() const { return s_; }
  const Mat4& covariance() const { return p_; }
  // Normalised estimation error squared, e^T P^-1 e with e = truth - estimate.
  double nees(const Vec4& truth) const;
  void reset(const Vec4& s0, const Mat4& p0) {
    s_ = s0;
    p_ = p0;
  }

 private:
  Vec4 s_;
  Mat4 p_;
};

// Covariance intersection with weight 1/2 of two estimates of the same state (used when groups
// merge: the two pairs' filters share the target's process noise, so their errors are
// correlated and the naive information sum would be overconfident).
BearingEkf fuse(const BearingEkf& a, const BearingEkf& b);

// eq. (111): I(s) = H^T R^-1 H for agents at known positions.
Mat4 fisher_information(const Vec2& target, const std::vector<Vec2>& agents, double sigma_w);
// eq. (115): the position block I'(s) / sigma_w^2, from bearings theta_i and distances d_i.
Mat2 fisher_position(const std::vector<double>& theta, const std::vector<double>& d, double sigma_w);
// The two left-hand sides of eq. (116): (sum sin(2 theta_i)/d_i^2, sum cos(2 theta_i)/d_i^2).
Vec2 optimality_residual(const std::vector<double>& theta, const std::vector<double>& d);
// The condition under eq. (116): 1/d_j^2 <= sum_{i != j} 1/d_i^2 for every j (N >= 2).
bool optimal_formation_exists(const std::vector<double>& d);

// Bearings that solve eq. (116) for distances d (N >= 2), found by a minimum-norm Newton
// iteration on phi_i = 2 theta_i from equal spacing (the closed form 2 pi / N of equal ranges is
// its fixed point). Then, because eq. (116) only sees 2 theta_i, every theta_i may be flipped
// about the target (theta + pi) and the set rotated: with `one_side` every agent is put on the
// side of the target the group looks from, the bearings fanned about `heading` (the direction
// from the group to the target) — the "flipped to one side" formation of Fig. 29 (b). For two
// equal ranges this is the perpendicular two-agent form of Sec. 6.4.5 (heading +- pi/4).
// Errors: InvalidArgument (N < 2, d <= 0), Infeasible (the condition above fails),
// NotConverged.
Expected<std::vector<double>> optimal_bearings(const std::vector<double>& d, double heading, bool one_side = true);
// The perpendicular two-agent form (Sec. 6.4.5): bearings heading - pi/4 and heading + pi/4.
std::vector<double> perpendicular_pair(double heading);

// Agent slots of a group of n agents whose centroid is `centre`, all at the same range from the
// target estimate `target`, with the one-sided optimal bearings about the centre's direction:
// slot i = target - rho (cos theta_i, sin theta_i), rho chosen so that the slots' centroid is
// `centre` (so the formation shrinks as the group closes in, as Fig. 30-31 show).
Expected<std::vector<Vec2>> formation_slots(const Vec2& target, const Vec2& centre, int n);

// eq. (117): V_c = (1/2) (r_c - r_T)^T M (r_c - r_T).
double tracking_cost(const Vec2& rc, const Vec2& rt, const Mat2& m);
// eq. (119): one step of length v towards the target estimate (eq. (118) with M = I normalises
// to the same direction). A step never overshoots: if |r_c - r_T| < v the centre stops at r_T.
Vec2 group_step(const Vec2& rc, const Vec2& rt, double v);

// Alg. 6.4.1, S4-S7, fed the group's cost V_{c,k} one step at a time.
// bar V_k = max_{s in [-r, 0]} V_{k+s} (as bar y of Alg. 6.1.4). The printed S5 says "if
// bar V <= K2 V, go to S1", i.e. keep the pair whenever the cost has not fallen, which contradicts
// the sentence after the algorithm ("if V_{k+1} - V_k <= K1 V_k whenever bar V_k <= K2 V_k, the
// distance converges") and the structure of Alg. 6.1.4 it copies. We implement the consistent
// reading (default): at step k + 1, merge iff (1) bar V_k <= K2 V_k and (2) V_{k+1} - V_k > K1 V_k,
// checked once the memory is full (k >= r). `as_printed` flips (1) to bar V_k > K2 V_k (S5 as
// printed) for comparison.
struct MergeParams {
  int memory = 10;  // r
  double k1 = 0.0;  // K1 (the -rho of Alg. 6.1.4; 0 = the simplified form)
  double k2 = 1.0;  // K2 (the 1 + epsilon of Alg. 6.1.4; 1 = the simplified form)
  bool as_printed = false;
};

class MergeCondition {
 public:
  explicit MergeCondition(MergeParams p = {}) : p_(p) {}
  // Feed V_{c,k}. Returns true when this value completes the merge condition (S7 at this step).
  bool push(double v);
  void reset() {
    memory_.clear();
    armed_ = false;
  }
  bool armed() const { return armed_; }
  const MergeParams& params() const { return p_; }

 private:
  MergeParams p_;
  std::deque<double> memory_;  // V_{k-r} .. V_k, newest last
  bool armed_ = false;
};

}  // namespace swarm::tracking
