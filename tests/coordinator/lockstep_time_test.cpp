// The group protocol in lock-step (Config::step_s): its time is the world step's, shared by every
// process, and stands still within a step. A member stopped inside one step for longer than the
// lease (the world waits for it) keeps its group; a dead one is left behind once the world steps
// on without it; what must happen inside a step (a just-released agent's quiet period, answers)
// still happens on each process's own clock. docs/GROUP_FORMATION.md, "Time".
#include <gtest/gtest.h>

#include <deque>
#include <string>
#include <variant>
#include <vector>

#include "swarm/groups/group_member.hpp"

namespace swarm::groups {
namespace {

using Input = std::variant<msg::GroupMessage, msg::Pose>;

// n agents at x = 0, 1, 2, ... on one host: one wall clock, the world's step shared. A stopped
// agent (SIGSTOP) takes no input and sends nothing; what is sent to it waits in its reader.
class Host {
 public:
  Host(int n, double step_s) {
    Config c;
    c.step_s = step_s;
    c.preferred_timeout_s = 1.5;  // as agent::group_config sets it for lock-step runs
    for (int i = 0; i < n; ++i) {
      members_.emplace_back(static_cast<msg::AgentId>(i), c);
      inbox_.emplace_back();
      stopped_.push_back(false);
    }
  }
  GroupMember& operator[](int i) { return members_[static_cast<std::size_t>(i)]; }
  double now() const { return now_; }
  // The world's next step: every running agent publishes its pose of it.
  void step(msg::Step k) {
    step_ = k;
    for (std::size_t i = 0; i < members_.size(); ++i) {
      if (stopped_[i]) continue;
      members_[i].set_step(k);
      msg::Pose p;
      p.agent_id = static_cast<msg::AgentId>(i);
      p.step = k;
      p.position = Vec3(static_cast<double>(i), 0.0, 0.0);
      const auto g = members_[i].group();
      p.group_id = g ? g->group_id : 0;
      for (auto& box : inbox_) box.push_back(p);
    }
  }
  void stop(int i) { stopped_[static_cast<std::size_t>(i)] = true; }
  void resume(int i) {
    stopped_[static_cast<std::size_t>(i)] = false;
    members_[static_cast<std::size_t>(i)].set_step(step_);  // it reads the world's clock first
  }
  // Wall time passes in 25 ms turns of every running agent's loop (inputs, then tick).
  void run_for(double s) {
    const double end = now_ + s;
    while (now_ < end - 1e-9) {
      now_ += 0.025;
      for (std::size_t i = 0; i < members_.size(); ++i) {
        if (stopped_[i]) continue;
        auto& m = members_[i];
        while (!inbox_[i].empty()) {
          const Input in = std::move(inbox_[i].front());
          inbox_[i].pop_front();
          if (const auto* g = std::get_if<msg::GroupMessage>(&in))
            m.on_message(*g, now_);
          else
            m.on_pose(std::get<msg::Pose>(in), now_);
        }
        m.tick(now_);
        route(i);
      }
    }
  }
  void request_help(int i, std::uint32_t n_min, std::vector<msg::AgentId> preferred) {
    (*this)[i].request_help(n_min, now_, "test", std::move(preferred));
    route(static_cast<std::size_t>(i));
  }
  void dissolve(int i) {
    (*this)[i].dissolve(now_, "switch back");
    route(static_cast<std::size_t>(i));
  }
  // Every event so far, as "agent:kind".
  const std::vector<std::string>& events() const { return events_; }
  bool any(const std::string& kind) const {
    for (const auto& e : events_)
      if (e.substr(e.find(':') + 1) == kind) return true;
    return false;
  }
  std::vector<msg::AgentId> counted(int i) { return (*this)[i].counted_members(now_); }

 private:
  void route(std::size_t i) {
    for (auto& m : members_[i].take_outbox())
      for (std::size_t j = 0; j < members_.size(); ++j)
        if (j != i) inbox_[j].push_back(m);
    members_[i].take_announcements();
    for (const auto& e : members_[i].take_events()) events_.push_back(std::to_string(i) + ":" + to_string(e.kind));
  }

  std::vector<GroupMember> members_;
  std::vector<std::deque<Input>> inbox_;
  std::vector<bool> stopped_;
  std::vector<std::string> events_;
  double now_ = 0.0;
  msg::Step step_ = 0;
};

// Steps 0..4 (the start-up quiet period passes), then agent 0 asks 1 and 2 at step 5 and the
// world steps on to `through`, 50 ms of wall time a step.
void form_group_of_three(Host& h, msg::Step through) {
  h.step(0);
  h.run_for(1.0);
  for (msg::Step k = 1; k <= through; ++k) {
    h.step(k);
    if (k == 5) h.request_help(0, 3, {1, 2});
    h.run_for(0.05);
  }
  ASSERT_EQ(h.counted(0), (std::vector<msg::AgentId>{0, 1, 2}));
}

const std::vector<msg::AgentId> kThree = {0, 1, 2};

}  // namespace

TEST(LockStepGroupTime, AMemberStoppedForFourLeasesInsideOneStepStaysInItsGroup) {
  Host h(4, 0.1);
  form_group_of_three(h, 10);
  h.step(11);
  h.stop(2);
  h.run_for(2.0);  // the world waits for agent 2: no step
  EXPECT_EQ(h.counted(0), kThree) << "the leader still counts the stopped member";
  h.resume(2);
  h.run_for(0.2);
  h.step(12);
  h.run_for(0.05);
  for (int a : {0, 1, 2}) EXPECT_EQ(h.counted(a), kThree) << "agent " << a;
  EXPECT_FALSE(h.any("removed")) << ::testing::PrintToString(h.events());
  EXPECT_FALSE(h.any("member_lost")) << ::testing::PrintToString(h.events());
  EXPECT_FALSE(h.any("estimator_moved")) << ::testing::PrintToString(h.events());
}

// The same stop in real time (step_s = 0, what lock-step runs did before): the lease runs on the
// wall clock, the leader drops the stopped member and the member leaves on waking.
TEST(LockStepGroupTime, InRealTimeTheSameStopRemovesTheMember) {
  Host h(4, 0.0);
  form_group_of_three(h, 10);
  h.step(11);
  h.stop(2);
  h.run_for(2.0);
  h.resume(2);
  h.run_for(0.2);
  EXPECT_TRUE(h.any("member_lost")) << ::testing::PrintToString(h.events());
  EXPECT_TRUE(h.any("removed")) << ::testing::PrintToString(h.events());
}

// A dead member: the world leaves it behind (clock.step_timeout_s) and steps on; once the steps
// have run out its lease, the leader removes it and recruits the free agent 3.
TEST(LockStepGroupTime, ADeadMemberIsRemovedOnceTheWorldHasSteppedOnForALease) {
  Host h(4, 0.1);
  form_group_of_three(h, 10);
  h.step(11);
  h.stop(2);
  h.run_for(5.0);  // the world's step timeout
  EXPECT_FALSE(h.any("member_lost")) << "not inside the step";
  for (msg::Step k = 12; k <= 22; ++k) {
    h.step(k);
    h.run_for(0.05);
  }
  EXPECT_TRUE(h.any("member_lost")) << ::testing::PrintToString(h.events());
  EXPECT_EQ(h.counted(0), (std::vector<msg::AgentId>{0, 1, 3})) << "agent 3 recruited in its place";
}

// The protocol's time stands still inside a step, but an agent released by a dissolved group is
// quiet on its own clock: a request made at the next step gets it inside that step.
TEST(LockStepGroupTime, AgentsReleasedByADissolvedGroupJoinARequestOfTheNextStep) {
  Host h(4, 0.1);
  form_group_of_three(h, 10);
  h.step(11);
  h.dissolve(0);
  h.run_for(0.05);
  EXPECT_TRUE(h[1].quiet(h.now()));
  h.step(12);
  h.request_help(3, 3, {2, 1});
  h.run_for(1.0);  // no step: the world waits for agent 3's request
  EXPECT_EQ(h.counted(3), (std::vector<msg::AgentId>{1, 2, 3}));
  EXPECT_FALSE(h.any("refused")) << ::testing::PrintToString(h.events());
}

// A preferred candidate that is stopped when asked is waited for, however long the stop inside
// the step: the group is the requester's choice, not whoever answered first (in real time the
// next nearest agent is asked after preferred_timeout_s).
TEST(LockStepGroupTime, AStoppedPreferredCandidateIsWaitedForInsideTheStep) {
  Host h(5, 0.1);
  h.step(0);
  h.run_for(1.0);
  h.step(1);
  h.run_for(0.05);
  h.step(2);
  h.stop(2);
  h.request_help(0, 3, {1, 2});
  h.run_for(3.0);
  h.resume(2);
  h.run_for(0.3);
  EXPECT_EQ(h.counted(0), kThree);
  EXPECT_EQ(h[3].role(), Role::Free);
}

}  // namespace swarm::groups
