#pragma once
// The agent's decision logic: pure (no DDS, no clock, no logging), driven by a transport shell.
// The DDS shell (agent/main.cpp) and the in-memory simulation (sim/) call it the same way:
//   1. on_reading() for each own reading delivered before step k (deliver_step < k), oldest first,
//   2. on_peer_pose() / on_peer_measurement() for what the rest of the swarm published,
//   3. act(k) once per step: it returns the pose (and messages) to publish for step k.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/random.hpp"
#include "swarm/core/types.hpp"
#include "swarm/messages.hpp"

namespace swarm::agent {

enum class Motion { SingleIntegrator, Unicycle };

struct GradientSeeking {
  double step = 0.5;           // delta_1 in eq. (49)
  double perturbation = 0.01;  // standard deviation of delta in eq. (52)
  // R in eq. (50)-(51) counts as singular when |det R| < singular_tol * |r_k-r_k-1| |r_k-1-r_k-2|.
  double singular_tol = 1e-3;
};

struct AgentConfig {
  msg::AgentId id = 0;
  std::uint32_t incarnation = 0;
  Vec3 start = Vec3::Zero();
  int dims = 2;                 // 2 or 3: the field's dimension
  double max_step = 0.5;        // largest move per step
  Motion motion = Motion::SingleIntegrator;
  double max_turn_rate = 0.0;   // radians per step (unicycle)
  double dt = 0.1;              // seconds per step (velocity = move / dt)
  GradientSeeking gradient;
  std::uint64_t seed = 1;
};

struct StepOutput {
  msg::Pose pose;                          // always
  std::vector<msg::Measurement> measurements;  // readings received since the last act, shared
  std::vector<msg::Event> events;
};

class AgentLogic {
 public:
  explicit AgentLogic(const AgentConfig& cfg);

  // The pose at step 0 (the start), published before the first act.
  msg::Pose initial_pose(double time_s) const;

  // An own reading has been delivered (deliver_step < the step about to be acted).
  // Readings of other agents or other incarnations are ignored.
  void on_reading(const msg::Reading& r);
  void on_peer_pose(const msg::Pose& p);
  void on_peer_measurement(const msg::Measurement& m);

  // Decide and take the move of step k (k >= 1).
  StepOutput act(msg::Step k, double time_s);

  const msg::Pose& pose() const { return pose_; }
  const AgentConfig& config() const { return cfg_; }
  // The most recent gradient estimate (eq. (50)-(52)), if any.
  std::optional<Vec3> last_gradient() const { return last_gradient_; }

 private:
  struct Sample {
    msg::Step step;
    Vec3 position;
    double value;
  };
  Vec3 estimate_gradient();
  Vec3 limit_motion(const Vec3& move);

  AgentConfig cfg_;
  msg::Pose pose_;
  Rng rng_;
  std::deque<Sample> history_;  // own readings, newest last (at most 3 kept)
  std::vector<msg::Measurement> pending_;
  std::optional<Vec3> last_gradient_;
  std::uint64_t event_seq_ = 0;
};

// Eq. (50)-(51): the gradient at r_k from the readings at r_k, r_k-1, r_k-2, in the plane of
// the two moves. Returns nothing when R is singular (the moves are parallel), the case of eq. (52).
std::optional<Vec3> gradient_from_three(const Vec3& r0, double y0, const Vec3& r1, double y1,
                                        const Vec3& r2, double y2, double singular_tol);
// Eq. (52) without the perturbation: the directional derivative along the last move.
Vec3 gradient_along_move(const Vec3& r0, double y0, const Vec3& r1, double y1);

}  // namespace swarm::agent
