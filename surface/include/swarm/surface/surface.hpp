#pragma once
// 3D level-surface curve tracking (thesis Ch. VII), pure: inputs in, outputs out.
//
// Conventions. n = grad z / |grad z| (Sec. 7.1.1). A curve on the level surface with unit tangent
// x1 has normal curvature kappa_n = x1' . n (eq. (121), left), so a surface bending away from n
// (a convex level surface of a field increasing outwards) has kappa_n < 0, and eq. (151)
// H_11 = -|grad z| kappa_n holds. The thesis orders the principal curvatures kappa^1 > kappa^2 yet
// tracks the circles of the cylinder (Fig. 39), whose curvature is the larger one in magnitude
// only; we order them by magnitude: kappa^1 is the one with the larger |kappa|.
#include <cstdint>
#include <optional>
#include <vector>

#include "swarm/core/expected.hpp"
#include "swarm/core/types.hpp"

namespace swarm::field {
class Field;
}

namespace swarm::surface {

// ---- Fig. 38 layout ------------------------------------------------------------------------
// Offsets of N agents from the formation centre in a body frame (e1, e2 tangent, e3 normal):
// agents 0..N-4 on a circle in the (e1, e2) plane (counter-clockwise about e3; adjacent agents
// `side` apart when symmetric, agent 0 on e1), agents N-3 and N-2 at -normal_offset and
// +normal_offset along e3, agent N-1 at the centre. The in-plane angles of a non-symmetric layout
// are the symmetric ones with a fixed irregular perturbation (+-12% of the spacing).
// Errors (Prop. 7.2.4): InvalidArgument when N < 6 (N - 3 < 3 in-plane agents cannot satisfy
// condition (138)); Singular when N = 7 and symmetric (the four in-plane directions are pairwise
// perpendicular, so sum omega_i kappa_i sin(2 theta_i) = 0 for every surface).
Expected<std::vector<Vec3>> fig38_layout(int n, double side, double normal_offset, bool symmetric = true);
// In-plane agent count N - 3 of a layout of N agents.
inline int in_plane_count(int n) { return n - 3; }

// ---- Alg. 7.2.1: discretised Taubin estimate ------------------------------------------------
struct TaubinEstimate {
  Vec3 normal = Vec3::UnitZ();  // n hat of S.1
  Vec3 t1 = Vec3::UnitX();      // principal direction of kappa1 (unit, tangent)
  Vec3 t2 = Vec3::UnitY();
  double kappa1 = 0.0;  // larger |kappa| (see the conventions above)
  double kappa2 = 0.0;
  double condition138 = 0.0;       // sum omega_i kappa_i sin(2 theta_i), eq. (138)
  bool directions_unique = false;  // |condition138| above the tolerance: t1, t2 are meaningful
  std::vector<double> kappa_i;     // directional curvatures of S.3
  std::vector<double> omega;       // weights of S.3 (sum 1, from the adjacent face areas)
};

// rc: formation centre; agents: the in-plane agents r_i, i = 1..N-3, counter-clockwise about the
// normal; points: their surface points r'_i on the level surface through rc (found by the search
// along n of Alg. 7.2.1); n_prev: the previous normal estimate (orients S.1).
// S.1 takes the face normals from the agents r_i, as printed. (Taking them from the surface
// points r'_i instead looks more accurate but is wrong for N = 6: three points at 120 degrees
// cannot tell the cos 2 theta part of their heights from a tilt of the plane, so the tilted face
// normal absorbs exactly the anisotropy Taubin needs and the two curvatures come out equal.)
// The principal curvatures are Taubin's kappa^1 = 3 l1 - l2, kappa^2 = 3 l2 - l1 from the
// eigenvalues l1, l2 of M_v on the tangent plane (eq. (135)).
// Errors: InvalidArgument (< 3 points, sizes differ, a point at rc), Singular (degenerate faces).
// A violated (138) (e.g. an umbilic point, a sphere) is not an error: the curvatures are still
// estimated and directions_unique is false.
Expected<TaubinEstimate> taubin_estimate(const Vec3& rc, const std::vector<Vec3>& agents,
                                         const std::vector<Vec3>& points, const Vec3& n_prev, double tolerance = 1e-9);
// Condition (138) alone: Singular with a message when |sum omega_i kappa_i sin 2 theta_i| <= tol.
Status check_condition_138(const TaubinEstimate& e, double tolerance = 1e-9);

// The search of Alg. 7.2.1 with the true field: the point r + t n with z = level nearest to r
// (Newton on t from 0, then bisection safeguard). NotConverged if none within |t| <= max_t.
Expected<Vec3> search_level(const field::Field& f, const Vec3& r, const Vec3& n, double level, double max_t = 1.0);

// The true principal frame of the level surface of f through r (from the Hessian of f by
// central differences of its gradient): the same conventions as TaubinEstimate.
TaubinEstimate true_principal(const field::Field& f, const Vec3& r);
// The error of an estimated principal direction x1 of kappa^1 against `truth`: the signed angle
// about the true normal from truth.t1 to x1's tangent part, in degrees, folded to (-90, 90]
// (directions, not vectors). The quantity of Fig. 41.
double direction_error_deg(const TaubinEstimate& truth, const Vec3& x1);
// The Hessian of f at r by central differences of the analytic gradient (step h).
Mat3 numerical_hessian(const field::Field& f, const Vec3& r, double h = 1e-4);

// ---- Alg. 7.2.3: geodesic curvature -------------------------------------------------------
struct GeodesicEstimate {
  double kappa = 0.0;           // Frenet-Serret curvature of the centre's path, S.2
  double kappa_g = 0.0;         // S.3 as printed: sqrt(kappa^2 - kappa_n^2) (0 when negative)
  double kappa_g_signed = 0.0;  // the same with the sign of (T_k - T_{k-1}) . x2 (the print has none)
};
// Positions r_{c,k-2}, r_{c,k-1}, r_{c,k}, r_{c,k+1}. InvalidArgument if two coincide.
Expected<GeodesicEstimate> geodesic_curvature(const Vec3& rkm2, const Vec3& rkm1, const Vec3& rk, const Vec3& rkp1,
                                              double kappa_n, const Vec3& x2);

// ---- Sec. 7.3: Hessian from curvatures -----------------------------------------------------
// eq. (154), corrected: the second difference of the readings of agents N-2, N, N-1 along n over
// the half-span h = |r_{N-1} - r_{N-2}| / 2, (z_{N-1} - 2 z_N + z_{N-2}) / h^2 for equal spacing
// (the print divides the difference of the two slopes by the full span 2h, which gives H_33 / 2;
// as_printed = true returns that).
double h33_from_normal_agents(double z_nm2, double z_n, double z_nm1, const Vec3& r_nm2, const Vec3& r_n,
                              const Vec3& r_nm1, bool as_printed = false);
// eq. (151)-(153) in the frame (x1, x2, n), returned in world coordinates R H_loc R^T, R = [x1 x2 n]:
// H11 = -|g| kappa_n, H12 = H21 = -|g| tau_g, H13 = d|g|/ds, H22 = -|g| kappa_1n, H23 = d|g|/ds1,
// H33 from eq. (154). Symmetric by construction.
Mat3 hessian_from_curvatures(const Vec3& x1, const Vec3& x2, const Vec3& n, double grad_norm, double kappa_n,
                             double kappa_1n, double tau_g, double dgrad_ds, double dgrad_ds1, double h33);

// ---- Sec. 7.1: steering ------------------------------------------------------------------
struct Frame {  // right-handed orthonormal frames
  Vec3 a = Vec3::UnitX(), b = Vec3::UnitY(), c = Vec3::UnitZ();
};
// Curve frame (x1, x2 = n x x1, n) and the centre's natural frame (X1, X2, N_c).
struct SteeringInput {
  Frame curve;         // a = x1, b = x2, c = n
  Frame natural;       // a = X1, b = X2, c = N_c
  double alpha = 1.0;  // ds/dt of eq. (121)
  double kappa_n = 0.0, kappa_g = 0.0;
  double f = 0.0;          // f(z(r_c)) = dh/dz of eq. (128)
  double grad_norm = 0.0;  // |grad z(r_c)|
  double mu = 1.0;
};
struct SteeringControl {
  double u = 0.0, v = 0.0;
};
// eq. (130). InvalidArgument when x1 . X1 <= 0 (outside the domain of eq. (128)).
Expected<SteeringControl> steering_control(const SteeringInput& in);
// One step ds of eq. (121), right: r += ds X1, then the frame turns with angular velocity
// omega = -u X2 + v N_c for ds (exact rotation, so the frame stays orthonormal).
void advance(Vec3& r, Frame& natural, const SteeringControl& c, double ds);
// f(z) = gain (z - C): satisfies B1-B2 (B3's barriers at z_min, z_max are not needed near C).
inline double level_feedback(double z, double level, double gain) { return gain * (z - level); }

// The part of v in the plane normal to the unit vector n.
inline Vec3 tangent_part(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

}  // namespace swarm::surface
