#pragma once
// Formation shape control through the Jacobi transform (thesis Sec. 4.3, eq. (37)-(41)), any N,
// 2D and 3D, and the formation shapes the strategies use.
//
// Positions are the columns of a Dim x N matrix R = [r_1 ... r_N].
// Jacobi vectors (eq. (38) generalised): q_j = sqrt(j/(j+1)) (r_{N-j} - mean(r_{N-j+1}, ..., r_N)),
// j = 1..N-1, which for N = 3 gives exactly q_1 = (r_2 - r_3)/sqrt(2), q_2 = (2 r_1 - r_2 - r_3)/sqrt(6).
//
// Erratum: eq. (37) writes [r_c, q_1, ..., q_{N-1}] = R Psi but eq. (39) prints Psi with the
// Jacobi weights as ROWS (its first row is (1/3, 1/3, 1/3)); (41) R = [r_c, q] Psi^-T matches the
// printed (row) form. Here jacobi_transform(N) is the matrix of eq. (37), i.e. the TRANSPOSE of
// the printed eq. (39), so that [r_c, q] = R * jacobi_transform(N) and R = [r_c, q] * jacobi_inverse(N).
#include <Eigen/Core>
#include <limits>

#include "swarm/core/expected.hpp"
#include "swarm/core/types.hpp"

namespace swarm::core {

// Orthonormal N x N matrix Phi: column 0 is 1/sqrt(N) (1, ..., 1), column j the unit Jacobi vector j.
MatX jacobi_orthonormal(int n);
// Psi of eq. (37): Phi with column 0 scaled to 1/N, so that R Psi = [r_c, q_1, ..., q_{N-1}].
MatX jacobi_transform(int n);
// Psi^-1 = diag(sqrt(N), 1, ..., 1) Phi^T, exact (no numerical inversion): R = [r_c, q] Psi^-1 (eq. (41)).
MatX jacobi_inverse(int n);

// [r_c, q_1, ..., q_{N-1}] from positions (eq. (37)) and back (eq. (41)).
MatX to_jacobi(const MatX& positions);
MatX from_jacobi(const MatX& jacobi);

struct FormationGains {
  double k1 = 1.0;                                             // eq. (40): stiffness on the shape error q_j - q_j^0
  double k2 = 2.0;                                             // eq. (40): damping on dq_j/dt
  double max_accel = std::numeric_limits<double>::infinity();  // saturation of |u_j| per Jacobi vector
};

// The discrete-time formation controller: eq. (40) u_j = -K1 (q_j - q_j^0) - K2 dq_j applied to
// the double integrator d2q_j = u_j with a zero-order hold over dt:
//   q_{k+1} = q_k + dt dq_k + dt^2/2 u_k,  dq_{k+1} = dq_k + dt u_k.
// The centre r_c (Jacobi column 0) follows its own acceleration command (the exploration
// strategy's motion control), decoupled by the transform. Each |u_j| is saturated at max_accel.
// Stable for the PD gains iff the 2 x 2 closed loop has spectral radius < 1 (stable_step()).
class FormationController {
 public:
  // desired_offsets: Dim x N desired positions relative to the centre (any translation is removed).
  FormationController(const MatX& desired_offsets, FormationGains gains);

  struct Step {
    MatX positions;
    MatX velocities;
    MatX accelerations;  // per agent, Dim x N (what each agent's motion layer executes)
  };
  // One step from positions R and velocities dR (Dim x N) with centre acceleration a_c (Dim).
  Expected<Step> step(const MatX& positions, const MatX& velocities, const VecX& center_accel, double dt) const;
  // Per-agent accelerations of eq. (40) mapped back through eq. (41), without integrating.
  Expected<MatX> accelerations(const MatX& positions, const MatX& velocities, const VecX& center_accel) const;

  const MatX& desired_jacobi() const { return q0_; }  // Dim x (N-1): q_j^0
  bool stable_step(double dt) const;
  // Shape error sum_j |q_j - q_j^0|^2.
  double shape_error(const MatX& positions) const;

 private:
  MatX q0_;
  FormationGains gains_;
  int n_;
  int dims_;
};

// Shapes, as offsets from the centre (columns sum to zero).
// N agents evenly spaced on a circle of radius a, first at angle `phase` (eq. (33)-(36)).
Mat2X regular_polygon(int n, double radius, double phase = 0.0);
// N agents on a line through the centre along `direction` (any length Dim), spaced by `spacing`.
MatX line_formation(int n, double spacing, const VecX& direction);
// The 3D layout of Ch. VII (Fig. 38): N - 3 agents on a circle of radius a in the plane normal to
// `normal` (first one along `tangent`), agents N-2 and N-1 at +-axial along the normal and agent N
// at the centre. Needs N >= 5 (Sec. 7.2); NotObservable below. The curvature estimate further needs
// N >= 6 and N != 7 (Prop. 7.2.4): see taubin_layout_admissible().
Expected<Mat3X> taubin_formation(int n, double radius, double axial, const Vec3& normal = Vec3::UnitZ(),
                                 const Vec3& tangent = Vec3::UnitX());
// The six-agent layout of Ch. VII: three on the circle, two on the normal axis, one at the centre.
Mat3X six_agent_layout(double radius, double axial);
// Prop. 7.2.4: N >= 6 and, for the symmetric layout, N != 7.
bool taubin_layout_admissible(int n);
// N points on a sphere of radius a (Fibonacci lattice), centred: a generic non-degenerate 3D group.
Mat3X sphere_formation(int n, double radius);

}  // namespace swarm::core
