#pragma once
// The agent's decision logic: pure (no DDS, no clock, no logging), driven by a transport shell.
// The DDS shell (agent/main.cpp) and the in-memory simulation (sim/) drive it the same way:
//   1. on_reading() for each own reading delivered before step k (deliver_step < k), oldest first,
//   2. on_peer_pose() / on_peer_measurement() / on_group_estimate() / on_switch() for what the
//      rest of the swarm published, and on_membership() for what the group-formation service
//      (a groups::GroupMember beside the logic) says about this agent,
//   3. advance(k) until it says done: it returns, step by step, what to publish. A strategy that
//      uses peers' data of step k-1 (switching, cooperative, fish) waits for that data: advance()
//      returns done = false and names what it waits for; the shell calls it again when new input
//      arrives. With force = true (wall-clock mode, or a shell that gave up waiting) it never
//      waits and uses the latest data it has. act(k) = advance(k, force = true) in one call.
//
// Strategies (scenario strategy.type): gradient (eq. (49)-(52)), switching (Alg. 6.1.4 / 6.2.1 with
// Alg. 6.3.1's N_min), cooperative (eq. (53) from step 1), fish_two / fish_nonrigid / fish_rigid
// (Sec. 5.3), tracking (Sec. 6.4: each reading carries a bearing of each target; every agent
// publishes its bearings of step k-1 as a measurement, waits for every live agent's, and steps the
// whole tracking::TrackTeam itself, so all agents hold the same groups, filters and merges; the
// groups are the group-formation service's: each group's lowest member asks for its pair at the
// first step; when Alg. 6.4.1's condition fails for a target's groups, their members wait while
// the leader of the lowest of them asks the service to merge the others into it, and every agent
// merges those groups in its team at the next step, once every member's pose shows the merged
// group (group g tracks target g mod targets); the lowest live member of each group publishes
// the group's estimate for the record; the agent moves to its formation slot), surface (Ch. VII,
// 3D: the same protocol with each agent's field reading, every agent stepping the whole
// surface::SurfaceTeam and taking its slot of the next Fig. 38 formation exactly).
// The step protocol of a cooperative step k (docs/ARCHITECTURE.md, "Strategies"):
//   A. every member publishes its measurement of step k-1 (its reading at pose k-1, or missing);
//   B. every member waits for all members' measurements of k-1 and feeds the SNR back-switch; the
//      estimator (the group's lowest id, from the protocol) runs the group filter and publishes
//      the GroupEstimate of step k-1, with every member's target and the dissolve flag;
//   C. every member waits for that estimate and moves to its target.
// Every member imports each estimate, so a new estimator continues with the same filter state.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarm/agent/step_window.hpp"
#include "swarm/core/random.hpp"
#include "swarm/core/types.hpp"
#include "swarm/messages.hpp"
#include "swarm/strategies/fish.hpp"
#include "swarm/strategies/group_estimator.hpp"
#include "swarm/strategies/self_organize.hpp"
#include "swarm/strategies/switching.hpp"
#include "swarm/surface/team.hpp"
#include "swarm/tracking/team.hpp"

namespace swarm::agent {

enum class Motion { SingleIntegrator, Unicycle };
enum class Strategy { Gradient, Switching, Cooperative, Fish, Tracking, Surface };
const char* to_string(Strategy s);

struct GradientSeeking {
  double step = 0.5;           // delta_1 in eq. (49)
  double perturbation = 0.01;  // standard deviation of delta in eq. (52)
  // R in eq. (50)-(51) counts as singular when |det R| < singular_tol * |r_k-r_k-1| |r_k-1-r_k-2|.
  double singular_tol = 1e-3;
};

struct SwitchingConfig {
  strategies::RazumikhinParams razumikhin;
  bool switch_back = true;
  strategies::SnrParams snr;
  strategies::GroupEstimatorParams group;
  bool nmin_all = true;            // Alg. 6.1.4 as in Sec. 6.3.1-6.3.2: every agent joins
  strategies::GroupSizing sizing;  // Alg. 6.3.1 S.4 otherwise
  int request_delay = 0;           // steps from the request to the first cooperative step
  bool one_group = false;          // strategy.groups: one (no request while a peer cooperates)
};

// Bearings-only tracking (Sec. 6.4, Alg. 6.4.1): every agent keeps the whole team.
struct TrackingConfig {
  tracking::TeamParams team;
  std::vector<Vec2> starts;  // every agent's start (the groups' first centres)
};

// 3D level-surface curve tracking (Ch. VII, Sec. 7.4): every agent keeps the whole formation.
struct SurfaceConfig {
  scenario::SurfaceCurveSpec spec;
  Vec3 centre = Vec3::Zero();  // the formation centre's start
  field::NoiseSpec noise;      // the filter's W (when spec.w is 0)
};

struct AgentConfig {
  msg::AgentId id = 0;
  std::uint32_t incarnation = 0;
  Vec3 start = Vec3::Zero();
  int dims = 2;                 // 2 or 3: the field's dimension
  int agent_count = 1;          // agents in the swarm (fish line index = id; N_min "all")
  double max_step = 0.5;        // largest move per step
  Motion motion = Motion::SingleIntegrator;
  double max_turn_rate = 0.0;   // radians per step (unicycle)
  double dt = 0.1;              // seconds per step (velocity = move / dt)
  Strategy strategy = Strategy::Gradient;
  GradientSeeking gradient;
  SwitchingConfig switching;    // switching, cooperative
  strategies::FishParams fish;  // fish
  TrackingConfig tracking;      // tracking
  SurfaceConfig surface;        // surface
  std::uint64_t seed = 1;
};

// What the group-formation service says about this agent (groups::GroupMember's role and view).
struct Membership {
  enum class Role { Free, Requesting, Reserved, Member };
  Role role = Role::Free;
  msg::GroupId group_id = 0;
  std::uint32_t epoch = 0;
  std::vector<msg::AgentId> members;  // sorted
  msg::AgentId estimator = 0;
  std::uint32_t n_min = 0;
  std::string refusal;       // reason of this agent's last refused request
  std::uint64_t refused = 0;  // how many of this agent's requests were refused so far
  bool operator==(const Membership&) const = default;
};

// The logic asks its group-formation service for help (Alg. 6.3.1 S.4).
struct HelpRequest {
  std::uint32_t n_min = 0;
  std::string reason;
  std::vector<msg::AgentId> candidates;  // the N_min - 1 nearest free agents at step k-1, nearest first
};

// The logic asks its group-formation service to merge its group with another (tracking,
// Alg. 6.4.1 S7; only the leader of the surviving group asks: groups::GroupMember::request_merge).
struct MergeRequest {
  msg::GroupId other_group = 0;
  msg::AgentId other_leader = 0;
  std::string reason;
};

struct StepOutput {
  msg::Pose pose;                              // when done
  std::vector<msg::Measurement> measurements;  // to publish on swarm/measurement
  std::vector<msg::GroupEstimate> estimates;   // to publish on swarm/group/estimate
  std::vector<msg::SwitchRequest> switches;    // to publish on swarm/switch
  std::vector<msg::Event> events;              // kind + detail; the shell stamps source and seq
  std::optional<HelpRequest> help;             // give to the group-formation service
  std::optional<MergeRequest> merge;           // give to the group-formation service
  bool dissolve = false;                       // tell the group-formation service: dissolve
};

struct Progress {
  bool done = false;
  std::string waiting_for;  // when not done
  StepOutput out;           // what this call produced (publish it now, even when not done)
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
  void on_group_estimate(const msg::GroupEstimate& e);
  void on_switch(const msg::SwitchRequest& s);
  void on_membership(const Membership& m);
  // Peers whose data a waiting step needs (live agents other than this one). Default: none are
  // known, and a waiting step waits only for what the strategy names explicitly.
  // A peer that leaves the set counts as gone until it is live again.
  void set_live_peers(std::set<msg::AgentId> peers);

  // Decide and take the move of step k (k >= 1); see the header comment.
  Progress advance(msg::Step k, double time_s, bool force);
  // The same into `pr` (cleared first; its vectors keep their storage: the in-process run).
  void advance(msg::Step k, double time_s, bool force, Progress& pr);
  StepOutput act(msg::Step k, double time_s);
  // Whether a waiting step says in words what it waits for (Progress::waiting_for; default on).
  // Off, waiting_for is a fixed placeholder and a step builds no strings (Monte Carlo sweeps).
  void set_describe_waits(bool on) { describe_waits_ = on; }

  const msg::Pose& pose() const { return pose_; }
  const AgentConfig& config() const { return cfg_; }
  bool uses_peers() const { return cfg_.strategy != Strategy::Gradient; }
  // The most recent gradient estimate (eq. (50)-(52)), if any.
  std::optional<Vec3> last_gradient() const { return last_gradient_; }
  // The N_min of this agent's last request (0 = none), for summaries.
  std::uint32_t last_n_min() const { return last_n_min_; }

 private:
  struct Sample {
    msg::Step step;
    Vec3 position;
    double value;
  };
  enum class Phase { Begin, Gated, Measured, Merging, Estimated, Done };  // Merging: tracking only
  Vec3 estimate_gradient();
  Vec3 individual_move();
  Vec3 fish_move();
  Vec3 limit_motion(const Vec3& move);
  bool gate(msg::Step k, Progress& pr) const;
  template <class Describe>
  void describe_wait(Progress& pr, Describe&& describe) const {
    if (describe_waits_) pr.waiting_for = describe();
    else pr.waiting_for = kUndescribedWait;
  }
  static constexpr const char* kUndescribedWait = "(undescribed)";
  const msg::Pose* peer_pose_at(msg::AgentId id, msg::Step s) const;
  void start_step(msg::Step k);
  void finish_step(msg::Step k, double time_s, const Vec3& move, Progress& pr);
  void event(Progress& pr, const std::string& kind, const std::string& detail);
  void emit_switch(Progress& pr, msg::Step s, msg::Mode from, msg::Mode to, const std::string& reason);
  HelpRequest size_request();
  bool cooperative_step(msg::Step k, bool force, Progress& pr, Vec3* move);
  bool tracking_step(msg::Step k, bool force, Progress& pr, Vec3* move);
  bool tracking_group_committed(bool force, Progress& pr);  // false while waiting
  bool tracking_merge_committed(int target, msg::Step k, bool force, Progress& pr);  // false while waiting
  bool merge_visible(int target, msg::Step k) const;
  std::vector<int> members_of_target(int target) const;
  std::vector<msg::AgentId> live_members(const std::vector<int>& members) const;  // sorted
  bool surface_step(msg::Step k, bool force, Progress& pr);
  void share_own_reading(msg::Step k, msg::GroupId gid, Progress& pr);
  bool team_member_live(msg::AgentId a) const;
  bool team_measurements(msg::Step k, bool force, Progress& pr);  // fills team_have_; false while waiting
  int lowest_live(const std::vector<int>& members) const;
  void become_individual();
  void start_cooperation(msg::Step k, Progress& pr);
  void adopt_estimator(msg::Step k, Progress& pr);

  AgentConfig cfg_;
  bool describe_waits_ = true;
  msg::Pose pose_;
  Rng rng_;
  std::deque<Sample> history_;  // own readings since the last reset, newest last (3 kept)
  std::vector<Sample> path_;    // individual readings (N_min's noise and slope estimates)
  static constexpr std::size_t kKeepSteps = 8;  // recent poses / measurements / estimates kept per source
  // One step's measurements of group members (at most one per agent).
  using StepMeasurements = std::vector<msg::Measurement>;
  StepWindow<Sample, kKeepSteps> own_by_step_;  // own readings by pose step (recent ones)
  std::vector<msg::Measurement> pending_;
  std::optional<Vec3> last_gradient_;
  std::set<msg::AgentId> live_peers_;
  std::set<msg::AgentId> gone_peers_;  // were live, are not (dead, or between incarnations)
  std::map<msg::AgentId, StepWindow<msg::Pose, kKeepSteps>> peers_;  // recent poses per peer
  StepWindow<StepMeasurements, kKeepSteps> measurements_;            // of any group
  std::map<msg::GroupId, StepWindow<msg::GroupEstimate, kKeepSteps>> estimates_;
  // Scratch of the cooperative step (kept to reuse their storage).
  std::vector<msg::Measurement> coop_have_, coop_ms_;
  std::vector<strategies::SnrSample> coop_samples_;
  std::set<std::pair<msg::AgentId, msg::Step>> resolved_;  // (requester, request step) ended

  // Step state.
  msg::Step step_ = 0;
  Phase phase_ = Phase::Done;

  // Mode machine.
  msg::Mode mode_ = msg::Mode::Individual;
  std::optional<strategies::RazumikhinSwitch> raz_;
  msg::Step request_step_ = 0;  // step whose pose said Requesting
  bool asked_ = false;          // the help request went to the group-formation service
  bool ask_again_ = false;      // cooperative strategy: refused, so ask again at this step's pose
  std::uint64_t refused_at_ask_ = 0;
  // The group we left while the protocol still listed us in it (the SNR back-switch, before the
  // shell's dissolve reached the protocol): that stale view is not adopted again. Once the
  // protocol shows anything else, a membership of that group is its new decision (the leader
  // recruited us back, e.g. after a healed partition; ignoring that left the group waiting for
  // our measurement at every step).
  std::optional<msg::GroupId> left_group_;
  bool left(const Membership& m) const;
  std::vector<Sample> fresh_;   // readings released since the last step (Razumikhin input)
  bool snr_back_ = false;       // the SNR back-switch fired at the last measured step
  msg::Step snr_step_ = ~msg::Step{0};  // the step whose samples the SNR back-switch has
  bool computed_estimate_ = false;      // phase B of this step ran as the group's estimator
  Membership membership_;
  std::optional<Membership> group_;  // the group we cooperate in (or are about to)
  msg::Step coop_start_ = 0;         // first cooperative step of group_
  std::optional<strategies::GroupEstimator> estimator_;
  std::optional<strategies::SnrBackSwitch> snr_;
  std::uint32_t last_n_min_ = 0;
  std::optional<strategies::FishController> fish_;
  std::optional<tracking::TrackTeam> team_;
  std::vector<tracking::TeamBearing> team_bearings_;  // scratch of the tracking step
  // Targets whose groups' Alg. 6.4.1 condition failed (-> the step of the bearings it failed on);
  // the team merges them once every member's pose shows the service's merged group.
  std::map<int, msg::Step> merge_due_;
  std::map<msg::GroupId, msg::Step> merge_asked_;  // (survivor's leader) groups asked to merge, when
  StepWindow<std::vector<double>, kKeepSteps> own_bearings_;  // tracking: own bearings by pose step
  std::optional<surface::SurfaceTeam> surface_;
  std::vector<const msg::Measurement*> team_have_;  // per agent, its measurement of k-1 (team strategies)
  std::optional<Vec3> place_at_;                    // surface: this step's position, exactly
};

// Eq. (50)-(51): the gradient at r_k from the readings at r_k, r_k-1, r_k-2, in the plane of
// the two moves. Returns nothing when R is singular (the moves are parallel), the case of eq. (52).
std::optional<Vec3> gradient_from_three(const Vec3& r0, double y0, const Vec3& r1, double y1,
                                        const Vec3& r2, double y2, double singular_tol);
// Eq. (52) without the perturbation: the directional derivative along the last move.
Vec3 gradient_along_move(const Vec3& r0, double y0, const Vec3& r1, double y1);

}  // namespace swarm::agent
