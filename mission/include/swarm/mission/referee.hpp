#pragma once
// The referee: knows the ground truth (the field's minima) and the scenario's stop condition.
// Pure: poses in, verdict out. Never used by agents.
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/field/field.hpp"
#include "swarm/messages.hpp"

namespace swarm::mission {

struct Verdict {
  bool stop = false;
  bool converged = false;
  std::string reason;            // "converged", "max_steps" or empty
  double min_distance = 0.0;     // smallest distance of any agent to its nearest source
  double best_true_value = 0.0;  // smallest true field value at any agent
  std::optional<msg::AgentId> closest_agent;
};

class Referee {
 public:
  Referee(const scenario::StopSpec& stop, const field::Field& field);
  // Judges step k from the poses of the live agents (at step k).
  Verdict judge(msg::Step k, const std::vector<msg::Pose>& poses) const;
  double distance_to_source(const Vec3& r) const;
  const field::Field& field() const { return field_; }
  // Whether one position satisfies every tolerance the scenario gives.
  bool at_source(const Vec3& r) const;

 private:
  scenario::StopSpec stop_;
  const field::Field& field_;
  std::vector<field::Source> minima_;  // computed once (a plume's are found by descent)
  double z_min_;
};

}  // namespace swarm::mission
