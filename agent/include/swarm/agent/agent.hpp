#pragma once
// AgentLogic: the agent's decision logic, pure (no DDS, no clock, no logging), driven by a
// transport shell (agent/shell, or the in-memory bus of sim/) through driver::AgentDriver. The
// step protocol (what is fed in, in which order, and what each strategy waits for) and the
// classes of the strategies (agent/src/strategy/): docs/ARCHITECTURE.md, "Strategies: what an
// agent waits for".
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "swarm/core/types.hpp"
#include "swarm/messages.hpp"
#include "swarm/strategies/fish.hpp"
#include "swarm/strategies/gradient.hpp"
#include "swarm/strategies/group_estimator.hpp"
#include "swarm/strategies/self_organize.hpp"
#include "swarm/strategies/switching.hpp"
#include "swarm/surface/team.hpp"
#include "swarm/tracking/team.hpp"

namespace swarm::agent {

enum class Motion { SingleIntegrator, Unicycle };
enum class Strategy { Gradient, Switching, Cooperative, Fish, Tracking, Surface };
const char* to_string(Strategy s);

using GradientSeeking = strategies::GradientParams;  // eq. (49)-(52)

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
  int dims = 2;           // 2 or 3: the field's dimension
  int agent_count = 1;    // agents in the swarm (fish line index = id; N_min "all")
  double max_step = 0.5;  // largest move per step
  Motion motion = Motion::SingleIntegrator;
  double max_turn_rate = 0.0;  // radians per step (unicycle)
  double dt = 0.1;             // seconds per step (velocity = move / dt)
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
  std::string refusal;        // reason of this agent's last refused request
  std::uint64_t refused = 0;  // how many of this agent's requests were refused so far
  bool operator==(const Membership&) const = default;
};

// The logic asks its group-formation service for help (Alg. 6.3.1 S.4).
struct HelpRequest {
  std::uint32_t n_min = 0;
  std::string reason;
  std::vector<msg::AgentId> candidates;  // asked first: the N_min - 1 nearest free agents at step k-1, nearest first
                                         // (every other live agent, by id, when every agent joins)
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

namespace detail {
struct AgentCore;
class AgentStrategy;
}  // namespace detail

class AgentLogic {
 public:
  explicit AgentLogic(const AgentConfig& cfg);
  ~AgentLogic();
  AgentLogic(AgentLogic&&) noexcept;
  AgentLogic& operator=(AgentLogic&&) noexcept;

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
  // The same one peer at a time: `p` joins the set / leaves it. A driver that learns of its peers
  // one by one calls these (a whole set per peer made the start of an N-agent in-process episode
  // cost N^3: 206 s for the first 20 steps at 1,000 agents).
  void add_live_peer(msg::AgentId p);
  void remove_live_peer(msg::AgentId p);

  // Decide and take the move of step k (k >= 1); see the header comment.
  Progress advance(msg::Step k, double time_s, bool force);
  // The same into `pr` (cleared first; its vectors keep their storage: the in-process run).
  void advance(msg::Step k, double time_s, bool force, Progress& pr);
  StepOutput act(msg::Step k, double time_s);
  // Whether a waiting step says in words what it waits for (Progress::waiting_for; default on).
  // Off, waiting_for is a fixed placeholder and a step builds no strings (Monte Carlo sweeps).
  void set_describe_waits(bool on);

  const msg::Pose& pose() const;
  const AgentConfig& config() const;
  bool uses_peers() const;
  // The most recent gradient estimate (eq. (50)-(52)), if any.
  std::optional<Vec3> last_gradient() const;
  // The N_min of this agent's last request (0 = none), for summaries.
  std::uint32_t last_n_min() const;

 private:
  std::unique_ptr<detail::AgentCore> core_;          // identity, motion, readings, peers, membership
  std::unique_ptr<detail::AgentStrategy> strategy_;  // the strategy's own state and decisions
};

}  // namespace swarm::agent
