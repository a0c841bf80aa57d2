#include "swarm/field/world.hpp"

#include <algorithm>
#include <utility>

#include "swarm/core/random.hpp"

namespace swarm::field {

World::World(WorldSpec spec, std::uint64_t seed)
    : spec_(std::move(spec)),
      seed_(seed),
      field_(make_field(spec_.field)),
      noise_(spec_.noise),
      latency_(spec_.latency) {}

Answer World::answer(const msg::Pose& pose, double now_s) const {
  Rng noise_rng(derive_seed(seed_, {pose.agent_id, pose.incarnation, pose.step, kNoiseStream}));
  Rng latency_rng(derive_seed(seed_, {pose.agent_id, pose.incarnation, pose.step, kLatencyStream}));

  const double z = field_->value(pose.position);
  const auto [lo, hi] = field_->reading_range();
  const double y = std::clamp(noise_.sample(z, pose.step, noise_rng), lo, hi);
  const LatencySample lat = latency_.sample(latency_rng);

  Answer a;
  a.reading.agent_id = pose.agent_id;
  a.reading.step = pose.step;
  a.reading.deliver_step = pose.step + lat.steps;
  a.reading.position = pose.position;
  a.reading.value = y;
  a.reading.taken_time_s = now_s;
  a.reading.delivered_time_s = now_s + lat.ms / 1000.0;
  a.reading.latency_ms = lat.ms;
  a.reading.dropped = lat.dropped;
  a.delay_ms = lat.ms;
  a.dropped = lat.dropped;
  return a;
}

}  // namespace swarm::field
