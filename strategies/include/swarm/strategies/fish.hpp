#pragma once
// Gradient-free, fish-school source seeking (thesis Sec. 5.3), one controller per agent.
//
// The agents of a school stand on a line; agent i knows only its own reading y_i and the
// positions of its neighbours on the line (left = index i-1, right = index i+1, from their poses).
// q is the unit vector along the line (from left to right; locally, through the neighbours), and
// q_perp = rot90(q) the common direction of motion. Each agent's velocity is
//   two agents, eq. (54)-(58):   v_i = (k y_i + C) e_i + k_p ((r_j - r_i).u - a) u,
//       u the unit vector from i to its neighbour j (this is eq. (55)-(56): (58) prints the
//       parallel term with the opposite sign for agent 1), e_i = q_perp in forward motion; in
//       circular motion agent 1 (the left one) turns to e_1 = -q_perp (phi_1 = theta + 3pi/2)
//       while agent 2 keeps phi_2 = theta + pi/2. Agent 1 switches to circular motion when its
//       perpendicular speed k y_1 + C drops below epsilon_1 (Sec. 5.3.1.2), and back to forward
//       motion when it exceeds epsilon_back (hysteresis; default 2 epsilon_1).
//   N agents, non-rigid, eq. (77)-(82):
//       v_i = (k y_i + C) q_perp + k_p sum_{j in N_i} ((r_j - r_i).q - a0_{j,i}) q,
//       a0_{j,i} = (j - i) a (equal spacing a along the line).
//   N agents, rigid, eq. (85)-(90): C replaced by a feedback on the perpendicular offsets,
//       v_i^perp = k y_i + C + k_d sum_{j in N_i} ((r_j - r_i).q_perp - b0_{j,i}), b0 = 0 (a
//       straight line), and the same parallel term (C = 0 is the printed form).
// Readings enter as y - y_offset (y_offset = 0 is the printed form); the design needs k y + C > 0.
#include <optional>

#include "swarm/core/types.hpp"

namespace swarm::strategies {

enum class FishDesign { TwoAgent, NonRigid, Rigid };
const char* to_string(FishDesign d);  // "fish_two" | "fish_nonrigid" | "fish_rigid"

struct FishParams {
  FishDesign design = FishDesign::TwoAgent;
  double k = 1e-4;            // speed per unit of reading, eq. (54)
  double c = 0.02;            // C, eq. (54)
  double kp = 1.0;            // k_p, eq. (55)-(56), (77)
  double kd = 1.0;            // k_d, eq. (85) (rigid only)
  double spacing = 0.2;       // a: desired distance between neighbours along q
  double epsilon1 = 0.0;      // circular-motion threshold (two-agent only); 0 = never
  double epsilon_back = 0.0;  // back to forward motion above this speed; 0 = 2 epsilon_1
  double y_offset = 0.0;      // subtracted from every reading
  double max_speed = 0.0;     // |v| saturation; 0 = none
};

struct FishNeighbours {
  std::optional<Vec3> left;   // position of agent i-1
  std::optional<Vec3> right;  // position of agent i+1
};

enum class FishMotion { Forward, Circular };

class FishController {
 public:
  // index: this agent's place on the line (0 = leftmost), count: agents in the school.
  FishController(FishParams p, int index, int count);
  // One step: the velocity (x, y, 0) to hold over the next dt.
  Vec3 step(double own_reading, const Vec3& own_position, const FishNeighbours& nb);
  FishMotion motion() const { return motion_; }
  // The unit vector q the agent used at its last step.
  const Vec2& q() const { return q_; }
  const FishParams& params() const { return p_; }
  int index() const { return index_; }

 private:
  FishParams p_;
  int index_;
  int count_;
  FishMotion motion_ = FishMotion::Forward;
  Vec2 q_ = Vec2::UnitX();
};

// The starting line of a school: `count` agents spaced `spacing` along `q` around `center`.
std::vector<Vec3> fish_line(int count, double spacing, const Vec3& center, const Vec2& q = Vec2::UnitX());

}  // namespace swarm::strategies
