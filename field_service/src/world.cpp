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
  const double y = std::clamp(noise_.sample(z, pose.step, noise_rng, &pose.position), lo, hi);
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
  if (!spec_.targets.empty()) {
    Rng bearing_rng(derive_seed(seed_, {pose.agent_id, pose.incarnation, pose.step, kBearingStream}));
    for (const MovingTarget& m : spec_.targets) {
      const TargetVec t = target_state(m, static_cast<double>(pose.step) * m.dt);
      a.reading.bearings.push_back(
          wrap_pi(bearing_to(t.head<2>(), pose.position.head<2>()) + m.sigma_w * bearing_rng.normal()));
    }
  }
  a.delay_ms = lat.ms;
  a.dropped = lat.dropped;
  return a;
}

std::vector<msg::TargetState> World::targets_at(msg::Step k) const {
  std::vector<msg::TargetState> out;
  for (std::size_t i = 0; i < spec_.targets.size(); ++i) {
    const TargetVec t = target_state(spec_.targets[i], static_cast<double>(k) * spec_.targets[i].dt);
    msg::TargetState s;
    s.target_id = static_cast<std::uint32_t>(i);
    s.step = k;
    s.position = Vec3(t[0], t[1], 0.0);
    s.velocity = Vec3(t[2], t[3], 0.0);
    out.push_back(s);
  }
  return out;
}

}  // namespace swarm::field
