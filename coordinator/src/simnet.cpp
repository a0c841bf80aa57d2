#include "swarm/groups/simnet.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

namespace swarm::groups {

using msg::AgentId;
using msg::GroupMsgKind;

SimNet::SimNet(std::uint64_t seed, Config cfg, std::vector<Vec3> positions, NetConfig net, double dt_s)
    : cfg_(cfg), net_(net), rng_(derive_seed(seed, {0x5e7})), dt_(dt_s) {
  slots_.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    Slot& s = slots_[i];
    s.id = static_cast<AgentId>(i + 1);
    s.position = positions[i];
    Config c = cfg_;
    c.incarnation = 0;
    s.member = std::make_unique<GroupMember>(s.id, c);
    s.clock_offset = net_.clock_skew_s * (rng_.uniform() - 0.5);
  }
}

bool SimNet::running(AgentId a) const { return slot(a).member && !slot(a).paused; }
bool SimNet::crashed(AgentId a) const { return !slot(a).member; }
bool SimNet::paused(AgentId a) const { return slot(a).member && slot(a).paused; }
const GroupMember* SimNet::agent(AgentId a) const { return slot(a).member.get(); }
std::uint32_t SimNet::incarnation(AgentId a) const { return slot(a).incarnation; }
const Vec3& SimNet::position(AgentId a) const { return slot(a).position; }

double SimNet::paused_time(AgentId a, double from, double to) const {
  double t = 0.0;
  for (auto [b, e] : slot(a).pauses) {
    const double lo = std::max(b, from), hi = std::min(e, to);
    if (hi > lo) t += hi - lo;
  }
  return t;
}

void SimNet::note(const std::string& what) {
  log(what);
  if (after_event) after_event(what);
}

msg::Pose SimNet::pose_of(const Slot& s) const {
  msg::Pose p;
  p.agent_id = s.id;
  p.incarnation = s.incarnation;
  p.time_s = now_;
  p.position = s.position;
  p.mode = msg::Mode::Individual;
  if (s.member && s.member->role() == Role::Member) {
    auto g = s.member->group();
    if (g) {
      p.group_id = g->group_id;
      p.mode = msg::Mode::Cooperative;
    }
  }
  return p;
}

void SimNet::log(const std::string& what) {
  if (!trace_enabled) return;
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << now_ << " " << what;
  trace.push_back(o.str());
}

void SimNet::collect(Slot& s) {
  if (!s.member) return;
  auto out = s.member->take_outbox();
  for (auto& m : out)
    if (m.kind == GroupMsgKind::Accept || m.kind == GroupMsgKind::Heartbeat || m.kind == GroupMsgKind::Commit)
      granted_.insert({s.id, m.group_id});
  for (auto& m : out) {
    ++sent_;
    ++sent_by_kind_[static_cast<std::size_t>(m.kind) % sent_by_kind_.size()];
    if (trace_enabled) {
      std::ostringstream o;
      o << "send " << s.id << "->" << msg::to_string(m.kind) << " to";
      for (auto r : m.recipients) o << " " << r;
      o << " rid=" << m.request_id << " g=" << m.group_id << " e=" << m.epoch << " members=";
      for (auto r : m.members) o << r << ",";
      o << " " << m.reason;
      log(o.str());
    }
    std::vector<AgentId> to = m.recipients;
    if (to.empty())
      for (auto& o : slots_) to.push_back(o.id);
    for (AgentId r : to) {
      if (r == s.id || r < 1 || r > slots_.size()) continue;
      if (rng_.uniform() < net_.loss) {
        ++lost_;
        continue;
      }
      const int copies = rng_.uniform() < net_.duplicate ? 2 : 1;
      for (int c = 0; c < copies; ++c) {
        InFlight f;
        f.at = now_ + rng_.uniform(net_.delay_min_s, net_.delay_max_s);
        f.order = order_++;
        f.to = r;
        f.m = m;
        queue_.push_back(std::move(f));
        std::push_heap(queue_.begin(), queue_.end(), std::greater<>());
      }
    }
  }
  for (auto& e : s.member->take_events()) {
    if (trace_enabled) {
      std::ostringstream o;
      o << "event " << s.id << " " << to_string(e.kind) << " g=" << e.group_id << " e=" << e.epoch << " members=";
      for (auto r : e.members) o << r << ",";
      o << " subj=";
      for (auto r : e.subjects) o << r << ",";
      o << " " << e.reason;
      log(o.str());
    }
    const bool own_commit = e.kind == GroupEvent::Kind::Committed && (e.request_id >> 32) == s.id;
    if (own_commit || e.kind == GroupEvent::Kind::Refused) {
      for (auto& r : requests_) {
        if (r.agent != s.id || r.incarnation != s.incarnation || r.ended) continue;
        r.ended = true;
        r.committed = own_commit;
        r.end_time_s = now_;
        r.reason = e.reason;
        r.members = e.members;
        break;
      }
    }
    events_.push_back({s.id, std::move(e)});
  }
  for (auto& a : s.member->take_announcements()) announcements_.push_back(std::move(a));
}

void SimNet::deliver(Slot& s, const msg::GroupMessage& m) {
  ++delivered_;
  const std::string what =
      "deliver " + std::string(msg::to_string(m.kind)) + " " + std::to_string(m.sender) + "->" + std::to_string(s.id);
  log(what);
  s.member->on_message(m, local(s));
  collect(s);
  if (after_event) after_event(what);
}

void SimNet::step() {
  now_ += dt_;
  for (auto& s : slots_) {
    if (!s.member || s.paused) continue;
    s.member->set_step(static_cast<msg::Step>(now_ / dt_ + 0.5));
    s.member->tick(local(s));
    collect(s);
    if (after_event) after_event("tick " + std::to_string(s.id));
  }
  for (auto& s : slots_) {
    if (!s.member || s.paused || now_ - s.last_pose < pose_period_s - 1e-9) continue;
    s.last_pose = now_;
    const msg::Pose p = pose_of(s);
    for (auto& o : slots_)
      if (o.member && !o.paused) o.member->on_pose(p, local(o));
  }
  while (!queue_.empty() && queue_.front().at <= now_) {
    std::pop_heap(queue_.begin(), queue_.end(), std::greater<>());
    InFlight f = std::move(queue_.back());
    queue_.pop_back();
    Slot& s = slot(f.to);
    if (!s.member) {
      ++lost_;
      continue;
    }
    if (s.paused) {
      s.held.push_back(std::move(f.m));
      continue;
    }
    deliver(s, f.m);
  }
}

void SimNet::run_for(double seconds) {
  const double end = now_ + seconds - 1e-9;
  while (now_ < end) step();
}

void SimNet::crash(AgentId a) {
  Slot& s = slot(a);
  if (!s.member) return;
  if (s.paused && !s.pauses.empty()) s.pauses.back().second = now_;
  s.member.reset();
  s.paused = false;
  s.held.clear();
  for (auto& r : requests_)
    if (r.agent == a && r.incarnation == s.incarnation && !r.ended) r.requester_crashed = true;
  note("crash " + std::to_string(a));
}

void SimNet::restart(AgentId a) {
  Slot& s = slot(a);
  if (s.member) return;
  ++s.incarnation;
  Config c = cfg_;
  c.incarnation = s.incarnation;
  s.member = std::make_unique<GroupMember>(a, c);
  s.member->on_pose(pose_of(s), local(s));
  s.member->tick(local(s));
  collect(s);
  note("restart " + std::to_string(a));
}

void SimNet::pause(AgentId a) {
  Slot& s = slot(a);
  if (!s.member || s.paused) return;
  s.paused = true;
  s.pauses.push_back({now_, std::numeric_limits<double>::infinity()});
  note("pause " + std::to_string(a));
}

void SimNet::resume(AgentId a) {
  Slot& s = slot(a);
  if (!s.member || !s.paused) return;
  s.paused = false;
  s.pauses.back().second = now_;
  s.member->tick(local(s));
  collect(s);
  note("resume " + std::to_string(a));
  auto held = std::move(s.held);
  s.held.clear();
  for (auto& m : held) {
    if (!s.member || s.paused) break;
    deliver(s, m);
  }
}

void SimNet::request_help(AgentId a, std::uint32_t n_min, const std::string& reason, std::vector<AgentId> preferred) {
  Slot& s = slot(a);
  if (!s.member || s.paused) return;
  RequestRecord r;
  r.agent = a;
  r.incarnation = s.incarnation;
  r.n_min = n_min;
  r.time_s = now_;
  requests_.push_back(r);
  s.member->request_help(n_min, local(s), reason, std::move(preferred));
  collect(s);
  note("request_help " + std::to_string(a) + " n_min=" + std::to_string(n_min));
}

void SimNet::dissolve(AgentId a, const std::string& reason) {
  Slot& s = slot(a);
  if (!s.member || s.paused) return;
  s.member->dissolve(local(s), reason);
  collect(s);
  note("dissolve " + std::to_string(a));
}

void SimNet::leave(AgentId a, const std::string& reason) {
  Slot& s = slot(a);
  if (!s.member || s.paused) return;
  s.member->leave(local(s), reason);
  collect(s);
  note("leave " + std::to_string(a));
}

void SimNet::request_merge(AgentId a, msg::GroupId other_group, AgentId other_leader) {
  Slot& s = slot(a);
  if (!s.member || s.paused) return;
  s.member->request_merge(other_group, other_leader, local(s), "merge");
  collect(s);
  note("request_merge " + std::to_string(a) + " with " + std::to_string(other_leader));
}

void SimNet::report_lost(AgentId dead) {
  for (auto& s : slots_) {
    if (s.id == dead || !s.member || s.paused) continue;
    s.member->on_peer_lost(dead, local(s));
    collect(s);
  }
  note("report_lost " + std::to_string(dead));
}

std::string SimNet::safety_violation() const {
  // Cheap on the common path (called after every event): no streams, no sets unless violated.
  const std::size_t n = slots_.size();
  auto& first = scratch_first_;
  auto& second = scratch_second_;
  first.assign(n + 1, 0);
  second.assign(n + 1, 0);
  std::string err;
  auto add = [&](AgentId x, msg::GroupId g) {
    if (x < 1 || x > n || g == 0) return;
    if (first[x] == 0 || first[x] == g)
      first[x] = g;
    else if (second[x] == 0)
      second[x] = g;
  };
  for (const auto& h : slots_) {
    if (!h.member) continue;
    const Role r = h.member->role();
    if (r == Role::Reserved) {
      if (h.member->group()) err += "agent " + std::to_string(h.id) + " is reserved but has a group; ";
      if (auto g = h.member->reserved_for()) add(h.id, *g);
      continue;
    }
    if (r != Role::Member) continue;
    const auto g = h.member->group();
    if (!g) {
      err += "agent " + std::to_string(h.id) + " is a member without a group; ";
      continue;
    }
    if (!std::count(g->members.begin(), g->members.end(), h.id))
      err += "agent " + std::to_string(h.id) + " is not in its own view of group " + std::to_string(g->group_id) + "; ";
    for (AgentId x : g->members) {
      if (!h.member->counts(x, local(h))) continue;
      add(x, g->group_id);
      if (x != h.id && !ever_granted(x, g->group_id))
        err += "agent " + std::to_string(h.id) + " counts " + std::to_string(x) + " in group " +
               std::to_string(g->group_id) + " although " + std::to_string(x) + " never accepted it; ";
    }
  }
  for (std::size_t x = 1; x <= n; ++x)
    if (second[x] != 0)
      err += "agent " + std::to_string(x) + " belongs to 2 groups: " + std::to_string(first[x]) + " and " +
             std::to_string(second[x]) + "; ";
  return err;
}

std::string SimNet::convergence_violation() const {
  std::ostringstream err;
  for (const auto& a : slots_) {
    if (!a.member || a.paused) continue;
    const Role r = a.member->role();
    if (r == Role::Reserved || r == Role::Requesting) err << "agent " << a.id << " still " << to_string(r) << "; ";
    if (r != Role::Member) continue;
    auto g = a.member->group();
    if (g->members.size() < cfg_.observable_min)
      err << "group " << g->group_id << " of " << g->members.size() << " members is below the observable minimum; ";
    for (AgentId b : g->members) {
      const auto& sb = slot(b);
      if (!sb.member || sb.paused || sb.member->role() != Role::Member) {
        err << "agent " << a.id << " lists " << b << " in group " << g->group_id << " but it is not a running member; ";
        continue;
      }
      auto gb = sb.member->group();
      if (gb->group_id != g->group_id || gb->epoch != g->epoch || gb->members != g->members)
        err << "agents " << a.id << " and " << b << " disagree on group " << g->group_id << "; ";
      if (!a.member->counts(b, local(a))) err << "agent " << a.id << " does not count member " << b << "; ";
    }
  }
  return err.str();
}

}  // namespace swarm::groups
