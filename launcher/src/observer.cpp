#include "observer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace swarm::launcher {

Observer::Observer(const dds::ParticipantOptions& p)
    : participant_(p),
      poses_reader_(participant_, {}, dds::History::KeepAll),
      clock_reader_(participant_, {}, dds::History::KeepAll),
      events_reader_(participant_),
      readings_reader_(participant_, dds::kAllAgentsPartition, dds::History::KeepAll),
      groups_reader_(participant_, {}, dds::History::KeepAll),
      switch_reader_(participant_, {}, dds::History::KeepAll),
      waitset_(participant_) {
  // Woken by a writer's match, not by its samples (poll): so that a writer that matches, writes
  // and leaves between two polls is still known by its identity when its samples are taken.
  waitset_.attach_matches(poses_reader_);
  waitset_.attach_matches(clock_reader_);
  waitset_.attach_matches(events_reader_);
  waitset_.attach_matches(readings_reader_);
  waitset_.attach_matches(groups_reader_);
  waitset_.attach_matches(switch_reader_);
}

namespace {
// Everything the reader holds (take returns at most its `max` at a time).
template <typename R, typename F>
void take_all(R& reader, F&& on_sample) {
  constexpr std::size_t kBatch = 1024;
  for (;;) {
    auto samples = reader.take(kBatch);
    for (auto& s : samples) on_sample(s);
    if (samples.size() < kBatch) return;
  }
}
}  // namespace

void Observer::poll(std::chrono::milliseconds timeout) {
  // A period, not a wake-up per sample (a stop or a writer's match cuts it short): the readers keep all, so
  // nothing is missed, and a run of thousands of samples a second does not wake the launcher
  // (and its fault injector's look at the control folder) for each of them. That wake-up cost
  // every lock-step step a share of the machine's cores (docs/ARCHITECTURE.md, "The critical
  // path").
  // (A match ends the wait early, also one that came while the caller was busy: its status stays
  // set until resolve_publications reads it. The caller polls again.)
  waitset_.wait(timeout);
  poses_reader_.resolve_publications();
  clock_reader_.resolve_publications();
  events_reader_.resolve_publications();
  readings_reader_.resolve_publications();
  groups_reader_.resolve_publications();
  switch_reader_.resolve_publications();
  take_all(clock_reader_, [&](auto& s) {
    if (!s.valid) return;
    clock_step_ = std::max(clock_step_, s.data.step);
    if (s.data.stop) {
      stopped_ = true;
      stop_reason_ = s.data.reason;
    }
  });
  take_all(poses_reader_, [&](auto& s) {
    if (s.valid) on_pose(s.data);
  });
  take_all(readings_reader_, [&](auto& s) {
    if (s.valid) on_reading(s.data);
  });
  take_all(events_reader_, [&](auto& s) {
    if (!s.valid) return;
    const msg::Event& e = s.data;
    if (e.kind == "agent_ready") {
      const auto d = nlohmann::json::parse(e.detail, nullptr, false);
      if (d.is_object() && d.contains("agent")) ready_s_[d["agent"].get<msg::AgentId>()] = d.value("ready_s", 0.0);
      if (!all_ready_at_ && expected_agents_ > 0 && ready_s_.size() >= expected_agents_)
        all_ready_at_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    }
    events_.push_back(e);
  });
  take_all(groups_reader_, [&](auto& s) {
    if (s.valid) on_group_state(s.data);
  });
  take_all(switch_reader_, [&](auto& s) {
    if (s.valid) switches_.push_back(s.data);
  });
  if (mirror_) mirror_->poll();
}

void Observer::on_pose(const msg::Pose& p) {
  auto it = poses_.find(p.agent_id);
  if (it != poses_.end() && it->second.incarnation == p.incarnation && p.step < it->second.step)
    violations_.push_back("agent " + std::to_string(p.agent_id) + ": step went back from " +
                          std::to_string(it->second.step) + " to " + std::to_string(p.step));
  poses_[p.agent_id] = p;
}

void Observer::on_reading(const msg::Reading& r) {
  ++readings_seen_;
  if (r.dropped) return;
  if (r.delivered_time_s + 1e-6 < r.taken_time_s || r.deliver_step < r.step)
    violations_.push_back("reading of agent " + std::to_string(r.agent_id) + " at step " + std::to_string(r.step) +
                          " delivered before it was taken");
  if (!any_reading_ || r.value < best_reading_) best_reading_ = r.value;
  any_reading_ = true;
}

void Observer::on_group_state(const msg::GroupState& g) {
  GroupRecord& rec = groups_[g.group_id];
  rec.id = g.group_id;
  if (rec.changes.empty()) rec.formed_step = g.formed_step;
  rec.members = g.members;
  rec.n_min = g.n_min;
  rec.changes.push_back(g.change + " at step " + std::to_string(g.step) + (g.reason.empty() ? "" : ": " + g.reason));
  if (g.dissolved) {
    rec.dissolved_step = g.step;
    for (auto m : g.members)  // (every member announces a dissolve: look up, never insert)
      if (const auto it = member_of_.find(m); it != member_of_.end() && it->second == g.group_id) member_of_.erase(it);
    return;
  }
  for (auto [agent, gid] : std::map<msg::AgentId, msg::GroupId>(member_of_))
    if (gid == g.group_id && std::find(g.members.begin(), g.members.end(), agent) == g.members.end())
      member_of_.erase(agent);
  for (auto m : g.members) {
    auto it = member_of_.find(m);
    const auto other = it == member_of_.end() ? groups_.end() : groups_.find(it->second);
    if (other != groups_.end() && other->first != g.group_id && !other->second.dissolved_step)
      violations_.push_back("agent " + std::to_string(m) + " in groups " + std::to_string(it->second) + " and " +
                            std::to_string(g.group_id) + " at once");
    member_of_[m] = g.group_id;
  }
}

}  // namespace swarm::launcher
