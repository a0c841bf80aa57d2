#pragma once
// Decentralised group formation (thesis Alg. 4.4.4 / 6.3.1 without the central computer), as a
// pure state machine in the style of etcd's raft library: messages and time go in, messages,
// announcements and events come out. No DDS, no logging, no clock reads, no threads; the same
// inputs always give the same outputs. One GroupMember runs inside every agent; the shell feeds
// it the GroupMessage / Pose samples it receives and calls tick() on a timer, and publishes what
// take_outbox() / take_announcements() return. Protocol: docs/GROUP_FORMATION.md.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/types.hpp"
#include "swarm/messages.hpp"

namespace swarm::groups {

struct Config {
  // Smallest group whose [z, grad z] is observable: 3 in 2D, 4 in 3D. Requests ask for at least
  // this many (N_min is clamped up to it), and a group below it that cannot recruit dissolves.
  std::uint32_t observable_min = 3;
  // Members broadcast a heartbeat to their group this often.
  double heartbeat_interval_s = 0.1;
  // A grant (Accept, Commit or Heartbeat) from an agent is valid this long after it was sent. A
  // holder counts an agent only while it holds a valid grant from it; an agent that leaves a
  // group does not join another until all its grants have expired (plus clock_margin_s).
  double lease_s = 0.5;
  // Bound on clock skew between agents plus the tick period; added to every "wait until my
  // grants expired" period.
  double clock_margin_s = 0.05;
  // Requests, Commits, Accepts and Merges are resent this often while unanswered.
  double retransmit_s = 0.1;
  // A candidate that has not answered after this long is not waited for: the next nearest free
  // agent is asked as well (the first one stays asked and may still accept).
  double candidate_timeout_s = 0.3;
  // The same for the requester's preferred candidates (its own choice, e.g. its nearest free
  // agents at the previous step), if longer. Lock-step runs set it (agent::group_config) so that
  // a slow answer on a loaded machine cannot change who joins: the group is then the one an
  // in-process run forms, at the cost of waiting up to this long for a candidate that is gone.
  double preferred_timeout_s = 0.0;
  // After this long a request may commit with fewer than N_min members if no other free agent
  // is known (Alg. 4.4.4, "if N < N_min").
  double give_up_s = 1.0;
  // Every request ends (committed or refused with a reason) this long after it started to be
  // asked (which is after the requester's own quiet period, if any).
  double request_timeout_s = 3.0;
  // A reserved agent that hears nothing from its requester this long gives up the reservation.
  double reserve_timeout_s = 0.5;
  // A merge proposal that gets no answer this long is dropped.
  double merge_timeout_s = 2.0;
  // Poses older than this are not used to pick candidates.
  double pose_stale_s = 1.0;
  // Quiet period after start: a (re)started agent does not accept or commit anything for this
  // long, so grants given by its previous incarnation have expired. < 0: lease_s + clock_margin_s.
  double restart_quiet_s = -1.0;
  // Incarnation of this process (the shell's restart counter; Pose.incarnation). It is encoded in
  // the high 32 bits of every seq number, so peers see a restart as a jump in seq.
  std::uint32_t incarnation = 0;
  // Lock-step runs (> 0: the world's dt): the protocol's time is the world step's, step * step_s
  // (set_step), the same in every process and in the in-process bus for the same step, and it
  // stands still within a step. Grant stamps, reservations, the request's candidate, preferred
  // and overall timeouts, merges and request priority count in it; a grant (and a member's own
  // silence) expires only once both it and the holder's `now` have run out lease_s (the protocol's
  // messages travel beside the world's barrier: a fast world can run a lease of steps before a
  // heartbeat arrives), and heartbeats are due when either moved on by the interval. So a process
  // stopped or starved while the world waits for it (the world cannot step without a live agent)
  // loses nothing; a dead agent is left behind by the world (clock.step_timeout_s), after which
  // both run out. What must still fire inside one step runs on `now` (the process's clock):
  // retransmits, the quiet period after leaving a group or a reservation (a requester waits inside
  // its step for a just-released agent), a request's give-up (commit with fewer once every
  // candidate answered), the re-asking of a candidate that refused for now, and pose staleness.
  // 0 (real time): everything runs on `now`. docs/GROUP_FORMATION.md, "Time".
  double step_s = 0.0;
};

enum class Role {
  Free,        // not in a group, not promised to anyone (possibly in a quiet period)
  Requesting,  // running its own request for help; refuses others' requests meanwhile
  Reserved,    // accepted someone's request, waiting for Commit or Abort
  Member,      // member of a committed group
};
const char* to_string(Role r);

struct GroupView {
  msg::GroupId group_id = 0;
  std::uint32_t epoch = 0;
  std::vector<msg::AgentId> members;  // sorted; the view as last adopted (may be stale at a non-leader)
  msg::AgentId estimator = 0;         // = leader: lowest id among the members this agent counts
  std::uint32_t n_min = 0;
  double formed_time_s = 0.0;
  msg::Step formed_step = 0;
};

struct GroupEvent {
  enum class Kind {
    Committed,       // a group formed (this agent's request, or this agent joined one)
    Refused,         // this agent's request ended without a group (reason says why)
    Joined,          // this agent was recruited into an existing group
    Recruited,       // (leader) new members joined the group
    MemberLost,      // (leader) a member was removed: lease expired, peer lost, left
    BelowMin,        // (leader) the group has fewer than N_min members (continues or recruits)
    EstimatorMoved,  // this agent became the estimator of its group
    Removed,         // this agent learned it is no longer a member (removed, or paused too long)
    Dissolved,       // the group this agent was in dissolved
    Merged,          // this agent's group absorbed another group, or was absorbed into one
  };
  Kind kind = Kind::Committed;
  msg::GroupId group_id = 0;
  std::uint64_t request_id = 0;
  std::uint32_t epoch = 0;
  std::vector<msg::AgentId> members;   // the group's members after the event
  std::vector<msg::AgentId> subjects;  // agents the event is about (lost, recruited...)
  std::uint32_t n_min = 0;
  double time_s = 0.0;
  std::string reason;
};
const char* to_string(GroupEvent::Kind k);

class GroupMember {
 public:
  GroupMember(msg::AgentId self, Config cfg);

  // ---- inputs ----
  // A sample of the group-protocol topic (any sender, including our own echo: ignored).
  void on_message(const msg::GroupMessage& m, double now_s);
  // A pose of any agent (our own too: it gives our position). Used to pick the nearest free
  // agents; a higher incarnation means the peer restarted.
  void on_pose(const msg::Pose& p, double now_s);
  // The transport says a peer died (DDS liveliness lost / process exit).
  void on_peer_lost(msg::AgentId peer, double now_s);
  // Ask the N_min - 1 nearest free agents to form a group with us (Alg. 4.4.4 S.2). N_min is
  // clamped up to Config::observable_min. Ends with a Committed event (group of N_min, or of
  // all the free agents if fewer, reason says so) or a Refused event with a reason, within
  // Config::request_timeout_s after the quiet period. Refused at once unless role() == Free.
  // `preferred`: agents to ask first (the caller's own choice of the nearest, made from the
  // poses of one step, so that which pose arrived last cannot change the group); the nearest
  // free agents by the latest poses fill in for any that refuse or are missing.
  void request_help(std::uint32_t n_min, double now_s, std::string reason, std::vector<msg::AgentId> preferred = {});
  // Leave our group and tell it to dissolve (switch back to individual, Alg. 6.2.1).
  void dissolve(double now_s, const std::string& reason);
  // Leave our group alone (the others continue or recruit).
  void leave(double now_s, const std::string& reason);
  // Propose to merge our group with another group (whose estimator/leader is other_leader);
  // only our estimator may propose. The group with the lower leader id survives (whichever
  // side proposed) and recruits the other's members; the other dissolves. Events: Merged.
  void request_merge(msg::GroupId other_group, msg::AgentId other_leader, double now_s, std::string reason);
  // Timers: heartbeats, leases, retransmits, timeouts. Call every <= heartbeat_interval_s / 2.
  void tick(double now_s);
  // Step stamped on outgoing messages and announcements (the shell's current step: the world's).
  // With Config::step_s it is also the protocol's time.
  void set_step(msg::Step s) { step_ = s; }
  // The protocol's time at `now`: step * step_s in lock-step, else now (grants carry it).
  double protocol_time(double now) const { return cfg_.step_s > 0 ? static_cast<double>(step_) * cfg_.step_s : now; }

  // ---- outputs (drained by the caller) ----
  std::vector<msg::GroupMessage> take_outbox();
  std::vector<msg::GroupState> take_announcements();  // publish on the GroupState topic
  std::vector<GroupEvent> take_events();

  // ---- queries ----
  msg::AgentId id() const { return self_; }
  Role role() const { return role_; }
  std::optional<GroupView> group() const;
  // The same view without a copy (nullptr unless a member); its estimator is group_estimator().
  const GroupView* group_view() const { return group_ && role_ == Role::Member ? &group_->view : nullptr; }
  msg::AgentId group_estimator() const { return leader(last_tick_); }
  // The group this agent is promised to while Reserved (the request's group id).
  std::optional<msg::GroupId> reserved_for() const;
  // True if this agent, as a member of its group, counts `agent` as a member at time now_s:
  // agent is in the view and (is us, or we hold an unexpired grant from it).
  bool counts(msg::AgentId agent, double now_s) const;
  // The members this agent counts right now (its own view filtered by leases).
  std::vector<msg::AgentId> counted_members(double now_s) const;
  bool is_estimator(double now_s) const;
  // True while the start-up / post-group quiet period runs (requests are not accepted).
  bool quiet(double now_s) const { return now_s < available_after_; }
  const Config& config() const { return cfg_; }

 private:
  struct Peer {
    Vec3 position = Vec3::Zero();
    msg::GroupId group_id = 0;
    double pose_time_s = -1e300;
    std::uint32_t incarnation = 0;
    bool lost = false;
  };
  enum class CandState { Asked, Accepted, Refused, Released };
  struct Cand {
    CandState state = CandState::Asked;
    double first_asked = 0.0;        // protocol time (answer waits)
    double first_asked_local = 0.0;  // now (give-up)
    double last_sent = -1e300;       // now (retransmits)
    double grant_time = -1e300;      // sender's protocol time of its latest Accept
    double retry_at = 1e300;         // now; refused for now (reserved / requesting): ask again then
    std::string reason;
  };
  // A request for members: our own request for help, or (leader) a recruit / merge for our group.
  struct Pending {
    std::uint64_t request_id = 0;
    msg::GroupId group_id = 0;
    double prio_time = 0.0;  // priority: (prio_time, self) lexicographic, smaller wins
    std::uint32_t n_min = 0;
    std::uint32_t want = 0;               // additional members wanted
    bool recruit = false;                 // for an existing group
    bool merge = false;                   // recruiting an absorbed group's members (do not give up early)
    std::vector<msg::AgentId> preferred;  // asked first (merge: the absorbed group's members)
    double started = 0.0;                 // now (give-up)
    double deadline = 0.0;                // protocol time
    std::string reason;
    std::map<msg::AgentId, Cand> cands;
  };
  struct Ask {  // a request as a candidate sees it
    msg::AgentId requester = 0;
    std::uint64_t request_id = 0;
    msg::GroupId group_id = 0;
    double prio_time = 0.0;
    std::uint32_t n_min = 0;
  };
  struct Reservation : Ask {
    double last_heard = 0.0;             // protocol time
    double accept_granted = -1e300;      // protocol time of our latest Accept (the grant)
    double last_accept_sent = -1e300;    // now (retransmits)
    double last_withdraw_sent = -1e300;  // now (retransmits)
    bool withdrawing = false;            // we asked the requester to release us (preempted)
  };
  struct Waiting : Ask {  // best preempting request while we wait for our release
    double heard = 0.0;   // protocol time
  };
  // Times below are protocol times unless marked `now`.
  struct Group {
    GroupView view;
    std::map<msg::AgentId, double> grant;  // latest grant time (sender's stamp) from each member
    std::map<msg::AgentId, double> added;  // when each member entered our view (pruning grace)
    double last_hb_sent = -1e300;
    bool was_leader = false;
    std::uint64_t request_id = 0;  // the request that formed the group
  };
  struct MergeProposal {
    msg::GroupId other_group = 0;
    msg::AgentId other_leader = 0;
    double started = 0.0;
    double last_sent = -1e300;  // now (retransmits)
    std::string reason;
  };

  // Plumbing, queries and inputs (group_member.cpp).
  void boot(double now);
  msg::GroupMessage make(msg::GroupMsgKind k, std::vector<msg::AgentId> to, double now) const;
  void send(msg::GroupMessage m);
  void emit(GroupEvent::Kind k, double now, std::string reason, std::vector<msg::AgentId> subjects = {},
            std::uint64_t request_id = 0);
  void announce(double now, const std::string& change, const std::string& reason, bool dissolved = false);
  void cool_down(double now);
  bool grant_valid(msg::AgentId a, double now) const;
  msg::AgentId leader(double now) const;
  void check_silence(double now);
  void peer_gone(msg::AgentId a, double now, const std::string& why);

  // Candidate side: answering requests, holding a reservation (group_candidate.cpp).
  void handle_request(const msg::GroupMessage& m, double now);
  void handle_abort(const msg::GroupMessage& m, double now);
  void accept(msg::AgentId requester, std::uint64_t request_id, msg::GroupId gid, double prio, std::uint32_t n_min,
              double now);
  void send_accept(double now);
  void send_withdraw(double now, std::string why);
  void release_reservation(double now, bool cool, const std::string& why);
  void candidate_tick(double now);  // the reservation's timers

  // Requester side: our request, or (leader) a recruit or merge (group_requester.cpp).
  void handle_answer(const msg::GroupMessage& m, double now);  // Accept / Refuse / Leave(withdraw)
  void start_recruit(std::uint32_t want, double now, const std::string& why, std::vector<msg::AgentId> preferred,
                     bool merge);
  void drive_pending(double now);  // ask_more, send_request, decide_pending
  void ask_more(Pending& p, std::uint32_t active, double now);
  void send_request(Pending& p, double now);
  void decide_pending(std::uint32_t accepted, double now);
  void finish_pending_commit(double now);
  void finish_pending_refuse(double now, const std::string& why);
  std::vector<msg::AgentId> free_candidates(const Pending& p, double now) const;
  // How long an asked candidate counts as about to answer (preferred_timeout_s or candidate_timeout_s).
  double answer_wait(const Pending& p, msg::AgentId candidate) const;
  Vec3 reference_position() const;
  void send_abort(std::vector<msg::AgentId> to, std::uint64_t request_id, msg::GroupId gid, std::string why,
                  double now);
  void release_open(const Pending& p, std::string why, double now);
  std::uint64_t next_request_id();

  // Member side: a committed group (group_membership.cpp).
  void handle_commit_or_heartbeat(const msg::GroupMessage& m, double now);
  void handle_leave(const msg::GroupMessage& m, double now);
  void handle_dissolve(const msg::GroupMessage& m, double now);
  void handle_merge(const msg::GroupMessage& m, double now);
  void member_tick(double now);
  void remove_members(const std::vector<msg::AgentId>& gone, double now, const std::string& why);
  void after_shrink(double now, const std::string& why);
  void adopt_view(std::uint32_t epoch, std::vector<msg::AgentId> members, std::uint32_t n_min, double now);
  void send_heartbeat(double now, std::vector<msg::AgentId> to);
  void leave_group(double now, GroupEvent::Kind why_kind, const std::string& why);
  void send_merge(msg::AgentId to, std::string why, double now);

  msg::AgentId self_;
  Config cfg_;
  Role role_ = Role::Free;
  bool booted_ = false;
  double last_tick_ = -1e300;
  double available_after_ = 0.0;     // now: the quiet period's end
  double last_grant_sent_ = -1e300;  // protocol time of the latest Accept/Heartbeat we sent (our promise)
  msg::Step step_ = 0;
  Vec3 self_pos_ = Vec3::Zero();
  std::uint64_t seq_ = 0;
  std::uint32_t request_counter_ = 0;

  std::map<msg::AgentId, Peer> peers_;
  std::map<msg::AgentId, std::uint64_t> last_seq_;
  std::optional<Pending> pending_;
  std::optional<Reservation> reservation_;
  std::optional<Waiting> waiting_;
  std::optional<Group> group_;
  std::optional<MergeProposal> merge_;
  // Groups we left recently -> true if it was dissolved (answer stale heartbeats with Dissolve).
  std::map<msg::GroupId, bool> left_groups_;

  std::vector<msg::GroupMessage> outbox_;
  std::vector<msg::GroupState> announcements_;
  std::vector<GroupEvent> events_;
};

}  // namespace swarm::groups
