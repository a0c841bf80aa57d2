#pragma once
// Individual gradient seeking (thesis Sec. 5.1, eq. (49)-(52)): one agent estimates the gradient
// from its last three readings and steps against it. Pure: the readings in, the move out; the
// only randomness is the perturbation of eq. (52), drawn from the generator it is given.
#include <cstdint>
#include <deque>
#include <optional>

#include "swarm/core/random.hpp"
#include "swarm/core/types.hpp"

namespace swarm::strategies {

struct GradientParams {
  double step = 0.5;           // delta_1 in eq. (49)
  double perturbation = 0.01;  // standard deviation of delta in eq. (52)
  // R in eq. (50)-(51) counts as singular when |det R| < singular_tol * |r_k-r_k-1| |r_k-1-r_k-2|.
  double singular_tol = 1e-3;
};

// One own reading: where it was taken (the pose of `step`) and its value.
struct PointReading {
  std::uint64_t step = 0;
  Vec3 position = Vec3::Zero();
  double value = 0.0;
};

// Eq. (50)-(51): the gradient at r_k from the readings at r_k, r_k-1, r_k-2, in the plane of
// the two moves. Returns nothing when R is singular (the moves are parallel), the case of eq. (52).
std::optional<Vec3> gradient_from_three(const Vec3& r0, double y0, const Vec3& r1, double y1, const Vec3& r2, double y2,
                                        double singular_tol);
// Eq. (52) without the perturbation: the directional derivative along the last move.
Vec3 gradient_along_move(const Vec3& r0, double y0, const Vec3& r1, double y1);

// The move of eq. (49) from an agent's recent readings (oldest first; the last three are used).
class GradientSeeker {
 public:
  // dims 2 or 3 (in 2D the perturbation and the exploratory step stay in the plane).
  GradientSeeker(const GradientParams& p, int dims, Rng rng) : p_(p), dims_(dims), rng_(rng) {}

  // -delta_1 g / |g| (eq. (49)) with g from eq. (50)-(52); with fewer than two readings (or a zero
  // gradient) an exploratory step of length delta_1 in a seeded random direction, so that the
  // next readings span a direction.
  Vec3 move(const std::deque<PointReading>& history);
  // The most recent gradient estimate that gave a move, if any.
  const std::optional<Vec3>& last_gradient() const { return last_gradient_; }

 private:
  Vec3 estimate(const std::deque<PointReading>& history);
  Vec3 random_direction();

  GradientParams p_;
  int dims_;
  Rng rng_;
  std::optional<Vec3> last_gradient_;
};

}  // namespace swarm::strategies
