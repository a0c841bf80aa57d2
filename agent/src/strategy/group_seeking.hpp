#pragma once
// The cooperative source seeking of Ch. VI, shared by strategy.type switching (switching.cpp) and
// cooperative (cooperative.cpp): gradient seeking while individual, the Razumikhin switch
// (Alg. 6.1.4), the request for help to the group-formation service with Alg. 6.3.1's N_min, the
// cooperative group step (eq. (53), docs/ARCHITECTURE.md "Strategies") and the SNR back-switch
// (Alg. 6.2.1). A variant says only when it asks for help.
//
// The step protocol of a cooperative step k:
//   A. every member publishes its measurement of step k-1 (its reading at pose k-1, or missing);
//   B. every member waits for all members' measurements of k-1 and feeds the SNR back-switch; the
//      estimator (the group's lowest id, from the protocol) runs the group filter and publishes
//      the GroupEstimate of step k-1, with every member's target and the dissolve flag;
//   C. every member waits for that estimate and moves to its target.
// Every member imports each estimate, so a new estimator continues with the same filter state.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "strategy/gradient.hpp"
#include "swarm/strategies/group_estimator.hpp"
#include "swarm/strategies/self_organize.hpp"
#include "swarm/strategies/switching.hpp"

namespace swarm::agent::detail {

class GroupSeeking : public AgentStrategy {
 public:
  explicit GroupSeeking(AgentCore& core);

  void on_reading(const msg::Reading& r) override;
  void on_group_estimate(const msg::GroupEstimate& e) override;
  void on_membership(const Membership& m) override;
  bool requested_at(msg::Step s) const override { return core_.mode == msg::Mode::Requesting && request_step_ == s; }
  bool begin(msg::Step k, bool force, Progress& pr) override;
  bool step(msg::Step k, bool force, Progress& pr, Vec3& move) override;
  msg::GroupId pose_group() const override {
    return (core_.mode == msg::Mode::Cooperative && group_) ? group_->group_id : 0;
  }
  std::optional<Vec3> last_gradient() const override { return seeker_.last_gradient(); }
  std::uint32_t last_n_min() const override { return last_n_min_; }

 protected:
  // The variant: whether a Razumikhin switch makes a request (switching), whether a refused
  // request is asked again from the next pose (cooperative), whether every agent joins.
  virtual bool requests_on_razumikhin() const = 0;
  virtual bool asks_again_when_refused() const = 0;
  virtual bool everyone_joins() const = 0;
  // Asks for help from the pose of step s (the request goes out at the next step).
  void request_at(msg::Step s) {
    core_.mode = msg::Mode::Requesting;
    request_step_ = s;
    asked_ = false;
  }

 private:
  using StepMeasurements = AgentCore::StepMeasurements;
  static constexpr std::size_t kKeepSteps = AgentCore::kKeepSteps;
  void emit_switch(Progress& pr, msg::Step s, msg::Mode from, msg::Mode to, const std::string& reason);
  HelpRequest size_request();
  bool cooperative_step(msg::Step k, bool force, Progress& pr, Vec3* move);
  void become_individual();
  void start_cooperation(msg::Step k, Progress& pr);
  void adopt_estimator(msg::Step k, Progress& pr);
  bool left(const Membership& m) const;

  strategies::GradientSeeker seeker_;
  strategies::RazumikhinSwitch raz_;
  std::vector<Sample> path_;   // individual readings (N_min's noise and slope estimates)
  std::vector<Sample> fresh_;  // readings released since the last step (Razumikhin input)
  std::map<msg::GroupId, StepWindow<msg::GroupEstimate, kKeepSteps>> estimates_;
  // Scratch of the cooperative step (kept to reuse their storage).
  std::vector<msg::Measurement> coop_have_, coop_ms_;
  std::vector<strategies::SnrSample> coop_samples_;

  msg::Step request_step_ = 0;  // step whose pose said Requesting
  bool asked_ = false;          // the help request went to the group-formation service
  bool ask_again_ = false;      // refused, so ask again at this step's pose
  std::uint64_t refused_at_ask_ = 0;
  // The group we left while the protocol still listed us in it (the SNR back-switch, before the
  // shell's dissolve reached the protocol): that stale view is not adopted again. Once the
  // protocol shows anything else, a membership of that group is its new decision (the leader
  // recruited us back, e.g. after a healed partition; ignoring that left the group waiting for
  // our measurement at every step).
  std::optional<msg::GroupId> left_group_;
  bool snr_back_ = false;               // the SNR back-switch fired at the last measured step
  msg::Step snr_step_ = ~msg::Step{0};  // the step whose samples the SNR back-switch has
  bool computed_estimate_ = false;      // phase B of this step ran as the group's estimator
  std::optional<Membership> group_;     // the group we cooperate in (or are about to)
  msg::Step coop_start_ = 0;            // first cooperative step of group_
  std::optional<strategies::GroupEstimator> estimator_;
  std::optional<strategies::SnrBackSwitch> snr_;
  std::uint32_t last_n_min_ = 0;
};

}  // namespace swarm::agent::detail
