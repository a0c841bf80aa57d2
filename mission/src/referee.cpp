#include "swarm/mission/referee.hpp"

#include <cmath>
#include <limits>

namespace swarm::mission {

Referee::Referee(const scenario::StopSpec& stop, const field::Field& field)
    : stop_(stop), field_(field), minima_(field.minima()), z_min_(field.z_min()) {}

double Referee::distance_to_source(const Vec3& r) const { return field_.distance_to_minimum(r, minima_); }

bool Referee::at_source(const Vec3& r) const {
  if (!stop_.value_tolerance && !stop_.distance_tolerance) return false;
  if (stop_.value_tolerance && !(std::abs(field_.value(r) - z_min_) < *stop_.value_tolerance)) return false;
  if (stop_.distance_tolerance && !(distance_to_source(r) < *stop_.distance_tolerance)) return false;
  return true;
}

Verdict Referee::judge(msg::Step k, const std::vector<msg::Pose>& poses) const {
  Verdict v;
  v.min_distance = std::numeric_limits<double>::infinity();
  v.best_true_value = std::numeric_limits<double>::infinity();
  std::size_t at = 0;
  for (const auto& p : poses) {
    const double d = distance_to_source(p.position);
    if (d < v.min_distance) {
      v.min_distance = d;
      v.closest_agent = p.agent_id;
    }
    v.best_true_value = std::min(v.best_true_value, field_.value(p.position));
    if (at_source(p.position)) ++at;
  }
  v.converged = !poses.empty() && (stop_.require_all ? at == poses.size() : at > 0);
  if (v.converged) {
    v.stop = true;
    v.reason = "converged";
  } else if (k >= stop_.max_steps) {
    v.stop = true;
    v.reason = "max_steps";
  }
  return v;
}

}  // namespace swarm::mission
