// GroupShell: DDS wiring of a GroupMember. See group_shell.hpp.
#include "swarm/groups/group_shell.hpp"

#include <stdexcept>

namespace swarm::groups {

ScriptedRequest parse_scripted_request(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("expected STEP:NMIN, got '" + text + "'");
  ScriptedRequest r;
  const std::string step = text.substr(0, colon), nmin = text.substr(colon + 1);
  const auto number = [&](const std::string& part, const char* what) {
    if (part.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument(std::string("bad ") + what + " in '" + text + "' (expected STEP:NMIN)");
    try {
      return std::stoull(part);
    } catch (const std::exception&) {
      throw std::invalid_argument(std::string("bad ") + what + " in '" + text + "' (expected STEP:NMIN)");
    }
  };
  const unsigned long long s = number(step, "STEP");
  const unsigned long long n = number(nmin, "NMIN");
  if (n == 0) throw std::invalid_argument("NMIN must be at least 1 in '" + text + "'");
  r.step = static_cast<msg::Step>(s);
  r.n_min = static_cast<std::uint32_t>(n);
  return r;
}

std::string check_scripted_request(const std::string& text) {
  try {
    parse_scripted_request(text);
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

namespace {
nlohmann::json event_json(const GroupEvent& e) {
  return {{"kind", to_string(e.kind)}, {"group", e.group_id}, {"epoch", e.epoch},   {"members", e.members},
          {"subjects", e.subjects},    {"n_min", e.n_min},    {"time_s", e.time_s}, {"reason", e.reason}};
}
constexpr std::size_t kMaxEvents = 200;
}  // namespace

GroupShell::GroupShell(dds::Participant& p, msg::AgentId self, Config cfg, std::shared_ptr<spdlog::logger> log,
                       Poses poses, Presence presence)
    : member_(self, cfg),
      log_(std::move(log)),
      msg_reader_(p, std::string{}, dds::History::Topic, dds::Sharing::pack),
      msg_writer_(p),
      state_writer_(p),
      self_(self) {
  if (poses == Poses::OwnReader) poses_.emplace(p, std::string{}, dds::History::Topic, dds::Sharing::pack);
  if (presence == Presence::Publish) presence_writer_.emplace(p);
}

void GroupShell::attach(dds::WaitSet& ws) {
  ws.attach(msg_reader_);
  if (poses_) ws.attach(*poses_);
}

void GroupShell::on_own_pose(const msg::Pose& p, double now_s) {
  member_.on_pose(p, now_s);
  publish_presence(p, now_s);
}

void GroupShell::publish_presence(const msg::Pose& p, double now_s) {
  if (presence_writer_ && presence_.due(p, now_s)) presence_writer_->write(p);
}

void GroupShell::on_pose_sample(const dds::Sample<msg::Pose>& s, double now_s) {
  if (s.valid) {
    member_.on_pose(s.data, now_s);
  } else if (!s.alive) {
    log_->info("group protocol: agent {} lost (DDS liveliness)", s.data.agent_id);
    member_.on_peer_lost(s.data.agent_id, now_s);
  }
  fed_since_tick_ = true;
}

void GroupShell::poll(double now_s, msg::Step step) {
  member_.set_step(step);
  bool any = false;
  if (poses_)
    for (auto& s : poses_->take()) {
      on_pose_sample(s, now_s);
      // The coordinator's agent publishes only swarm/pose: its presence comes from here.
      if (s.valid && s.data.agent_id == self_) publish_presence(s.data, now_s);
      any = true;
    }
  any |= fed_since_tick_;
  fed_since_tick_ = false;
  for (auto& s : msg_reader_.take()) {
    if (!s.valid) continue;
    if (s.data.sender != member_.id()) {
      ++received_;
      ++received_by_kind_[msg::to_string(s.data.kind)];
    }
    member_.on_message(s.data, now_s);
    any = true;
  }
  // Tick at least every 25 ms (heartbeat_interval_s / 2 or less) and after any input.
  if (any || now_s - last_tick_ >= 0.025) {
    member_.tick(now_s);
    last_tick_ = now_s;
  }
  flush(now_s);
}

void GroupShell::request_help(std::uint32_t n_min, double now_s, std::string reason,
                              std::vector<msg::AgentId> preferred) {
  log_->info("group protocol: asking for help (N_min {}): {}", n_min, reason);
  RequestRecord r;
  r.at_s = now_s;
  r.n_min = n_min;
  r.reason = reason;
  r.sent_at_request = msg_writer_.written();
  requests_.push_back(std::move(r));
  member_.request_help(n_min, now_s, std::move(reason), std::move(preferred));
  flush(now_s);
}

void GroupShell::dissolve(double now_s, const std::string& reason) {
  member_.dissolve(now_s, reason);
  flush(now_s);
}

void GroupShell::request_merge(msg::GroupId other_group, msg::AgentId other_leader, double now_s, std::string reason) {
  log_->info("group protocol: proposing to merge group {} (leader {}): {}", other_group, other_leader, reason);
  member_.request_merge(other_group, other_leader, now_s, std::move(reason));
  flush(now_s);
}

void GroupShell::leave(double now_s, const std::string& reason) {
  member_.leave(now_s, reason);
  flush(now_s);
}

void GroupShell::prime_message_writer() {
  msg::GroupMessage m{};
  m.sender = self_;
  msg_writer_.dispose(m);
}

msg::GroupId GroupShell::group_id() const {
  const auto g = member_.group();
  return g ? g->group_id : 0;
}

void GroupShell::flush(double now_s) {
  for (auto& m : member_.take_outbox()) {
    ++sent_by_kind_[msg::to_string(m.kind)];
    msg_writer_.write(m);
  }
  for (auto& a : member_.take_announcements()) state_writer_.write(a);
  for (auto& e : member_.take_events()) {
    ++event_counts_[to_string(e.kind)];
    std::string members;
    for (auto m : e.members) members += (members.empty() ? "" : ",") + std::to_string(m);
    log_->info("group event {}: group {} epoch {} members [{}] n_min {}{}{}", to_string(e.kind), e.group_id, e.epoch,
               members, e.n_min, e.reason.empty() ? "" : ": ", e.reason);
    if (!requests_.empty() && !requests_.back().outcome &&
        (e.kind == GroupEvent::Kind::Committed || e.kind == GroupEvent::Kind::Refused)) {
      requests_.back().outcome = e;
      log_->info("group protocol: request ended ({}) {:.1f} ms after it was made", to_string(e.kind),
                 (e.time_s - requests_.back().at_s) * 1000.0);
    }
    if (events_.size() < kMaxEvents) events_.push_back(event_json(e));
    if (sink_) sink_(e);
  }
  (void)now_s;
}

nlohmann::json GroupShell::topics_report() const {
  return {{"swarm/group/msg",
           {{"written", msg_writer_.written()},
            {"received", received_},
            // (pack mode) messages this agent's view of the pack's reader let go while it did not take
            {"overflowed", msg_reader_.overflowed()},
            {"sent_by_kind", sent_by_kind_},
            {"received_by_kind", received_by_kind_}}},
          {"swarm/group/state", {{"written", state_writer_.written()}}},
          {"swarm/presence", {{"written", presence_writer_ ? presence_writer_->written() : 0}}}};
}

nlohmann::json GroupShell::groups_report(double now_s) const {
  nlohmann::json reqs = nlohmann::json::array();
  for (const auto& r : requests_) {
    nlohmann::json j = {{"at_s", r.at_s}, {"n_min", r.n_min}, {"reason", r.reason}};
    if (r.outcome) {
      j["result"] = to_string(r.outcome->kind);
      j["latency_s"] = r.outcome->time_s - r.at_s;
      j["group"] = r.outcome->group_id;
      j["members"] = r.outcome->members;
      j["outcome_reason"] = r.outcome->reason;
    } else {
      j["result"] = "pending";
    }
    reqs.push_back(j);
  }
  const auto g = member_.group();
  return {{"role", to_string(member_.role())},
          {"group", g ? nlohmann::json(g->group_id) : nlohmann::json(nullptr)},
          {"members", g ? nlohmann::json(g->members) : nlohmann::json::array()},
          {"estimator", g ? nlohmann::json(member_.is_estimator(now_s)) : nlohmann::json(false)},
          {"requests", reqs},
          {"event_counts", event_counts_},
          {"events", events_}};
}

}  // namespace swarm::groups
