#pragma once
// The simulated world: a field, its measurement noise and the delivery latency. Pure: the field
// service process asks it to answer each pose and does the timing itself.
#include <cstdint>
#include <memory>
#include <optional>

#include "swarm/field/field.hpp"
#include "swarm/field/latency.hpp"
#include "swarm/field/noise.hpp"
#include "swarm/field/target.hpp"
#include "swarm/messages.hpp"

namespace swarm::field {

struct WorldSpec {
  FieldSpec field;
  NoiseSpec noise;
  LatencySpec latency;
  // Bearings-only tracking (Sec. 6.4): the targets whose bearings every reading carries.
  std::vector<MovingTarget> targets;
};

struct Answer {
  msg::Reading reading;
  double delay_ms = 0.0;
  bool dropped = false;
};

// Random streams of derive_seed(seed, {agent_id, incarnation, step, stream}).
inline constexpr std::uint64_t kNoiseStream = 1;
inline constexpr std::uint64_t kLatencyStream = 2;
inline constexpr std::uint64_t kBearingStream = 3;

class World {
 public:
  // Throws std::invalid_argument if the field spec is invalid.
  World(WorldSpec spec, std::uint64_t seed);
  const Field& field() const { return *field_; }
  const NoiseModel& noise() const { return noise_; }
  const LatencyModel& latency() const { return latency_; }
  const WorldSpec& spec() const { return spec_; }
  std::uint64_t seed() const { return seed_; }

  // The reading for one pose, a pure function of (seed, agent_id, incarnation, step, position):
  //   agent_id, step, position    = the pose's;
  //   value                       = z(position) + noise, clamped to field().reading_range();
  //   deliver_step                = step + latency.steps;
  //   taken_time_s                = now_s;
  //   latency_ms = delay_ms       = the sampled delay;
  //   delivered_time_s            = now_s + delay_ms / 1000 (planned; the service overwrites it
  //                                 with the actual time when it publishes);
  //   dropped                     = the drop decision (a dropped reading is never delivered);
  //   bearings                    = per target, in order: wrap(bearing to the target at step
  //                                 + w), w ~ N(0, sigma_w^2) (eq. (103)); empty without targets.
  Answer answer(const msg::Pose& pose, double now_s) const;

  // The targets' true states at step k (for the recording; target_id = index), none without targets.
  std::vector<msg::TargetState> targets_at(msg::Step k) const;

  // Distance of r to the nearest minimum of the field (for progress and stop conditions).
  double distance_to_source(const Vec3& r) const { return field_->distance_to_minimum(r); }

 private:
  WorldSpec spec_;
  std::uint64_t seed_;
  std::unique_ptr<Field> field_;
  NoiseModel noise_;
  LatencyModel latency_;
};

}  // namespace swarm::field
