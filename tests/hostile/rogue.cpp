// swarm-rogue: a hostile participant for the hostile-peer tests (issue 17). It joins a run's DDS
// domain with nothing but the Cyclone C API, the C types that idlc generates from idl/swarm.idl
// and the topic table (names, QoS), as any process on the machine could, watches the run's clock,
// and at a chosen step publishes forged samples: the attacks of issue 17, one per --attack.
//
//   swarm-rogue --domain D [--config URI] --attack NAME [--identity STRING] [--at-step K]
//               [--steps N] [--source X,Y] [--min-readers N] [--partition P] [--timeout S]
//
// --identity is the USER_DATA of its writers: what a swarm process announces about itself
// (dds::ParticipantOptions::identity, "agent-3", "field_service"), so the rogue can claim to be
// one of them. --partition puts its writers in a partition (secure mode puts each process's
// writers in its own: `agent.1`). It prints one JSON object (what it wrote, at which step) and exits 0 once every
// forged sample was acknowledged by the readers it matched; 3 when the run ended (or --timeout
// passed) before its clock reached --at-step; 2 on a bad flag; 1 on a DDS error.
#include <dds/dds.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rogue_unbounded.h"
#include "swarm.h"
#include "swarm/dds/topics.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

constexpr const char* kAttacks[] = {
    "pose-at-source",      // agent 0's pose at the source, every step for --steps steps
    "clock-stop",          // Clock{stop = true, reason = "converged"}
    "clock-jump",          // Clock{step + 1,000,000}
    "estimate-forged",     // the group's estimate from an unknown estimator id, NaN centre, far targets
    "group-seq-max",       // a group message from sender 0 with seq = 2^64 - 1
    "incarnation",         // agent 1's pose with incarnation + 1
    "phantom-agents",      // poses and measurements of agents 3, 10^9 and 2^32 - 1
    "forged-kill",         // the launcher's event of a kill of agent-1 that never happened
    "forged-group-state",  // two live groups that share agent 0 (an invariant violation)
    "flood",               // 20,000 events and 20,000 stale poses as fast as the readers take them
    "oversized-string",    // an event whose detail is 16 MiB and a clock whose reason is 16 MiB
    "oversized-sequence",  // a group message with 4 Mi recipients (over the IDL bound)
};

struct Options {
  dds_domainid_t domain = 0;
  std::string config;
  std::string attack;
  std::string identity;
  std::uint64_t at_step = 5;
  std::uint64_t steps = 1;
  std::string partition;          // of every writer; empty: the default partition
  std::uint32_t min_readers = 1;  // readers each writer of the attack must have matched first
  double source_x = 10, source_y = 10;
  double timeout_s = 60;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "swarm-rogue: " << why << "\nattacks:";
  for (const char* a : kAttacks) std::cerr << ' ' << a;
  std::cerr << '\n';
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  bool have_domain = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--domain") {
        o.domain = static_cast<dds_domainid_t>(std::stoul(value()));
        have_domain = true;
      } else if (a == "--config")
        o.config = value();
      else if (a == "--attack")
        o.attack = value();
      else if (a == "--identity")
        o.identity = value();
      else if (a == "--partition")
        o.partition = value();
      else if (a == "--at-step")
        o.at_step = std::stoull(value());
      else if (a == "--steps")
        o.steps = std::stoull(value());
      else if (a == "--timeout")
        o.timeout_s = std::stod(value());
      else if (a == "--min-readers")
        o.min_readers = static_cast<std::uint32_t>(std::stoul(value()));
      else if (a == "--source") {
        const std::string v = value();
        const auto comma = v.find(',');
        if (comma == std::string::npos) usage("--source takes X,Y");
        o.source_x = std::stod(v.substr(0, comma));
        o.source_y = std::stod(v.substr(comma + 1));
      } else
        usage("unknown flag " + a);
    } catch (const std::invalid_argument&) {
      usage(a + ": not a number");
    } catch (const std::out_of_range&) {
      usage(a + ": out of range");
    }
  }
  if (!have_domain) usage("--domain is required");
  bool known = false;
  for (const char* k : kAttacks) known = known || o.attack == k;
  if (!known) usage("unknown --attack '" + o.attack + "'");
  if (o.steps == 0) usage("--steps must be >= 1");
  return o;
}

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(what + ": " + dds_strretcode(rc));
  return rc;
}

// The rogue's participant: the run's domain with the shipped configuration, writers that announce
// --identity (as swarm processes do, dds/src/entity.cpp) and the topics' own QoS.
class Rogue {
 public:
  explicit Rogue(const Options& o) : identity_(o.identity), partition_(o.partition), domain_(o.domain) {
    if (!o.config.empty()) {
      const dds_entity_t d = dds_create_domain(o.domain, o.config.c_str());
      if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) check(d, "create domain");
      if (d > 0) domain_entity_ = d;
    }
    participant_ = check(dds_create_participant(o.domain, nullptr, nullptr), "create participant");
  }
  ~Rogue() {
    for (dds_entity_t p : extra_participants_) dds_delete(p);
    dds_delete(participant_);
    // A domain created with dds_create_domain outlives its participants: delete it too, or its
    // threads still run (DDS Security's encrypting with OpenSSL) while exit() cleans OpenSSL up,
    // which crashed the rogue with SIGSEGV after its work in about 1 of 2 secure runs.
    if (domain_entity_ > 0) dds_delete(domain_entity_);
  }
  Rogue(const Rogue&) = delete;
  Rogue& operator=(const Rogue&) = delete;

  template <typename M>
  dds_entity_t topic(const dds_topic_descriptor_t* desc) {
    const std::string name = swarm::dds::Topic<M>::name;
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    return topics_[name] = check(dds_create_topic(participant_, desc, name.c_str(), nullptr, nullptr), name);
  }
  template <typename M>
  dds_entity_t writer(const dds_topic_descriptor_t* desc) {
    dds_qos_t* q = dds_create_qos();
    dds_copy_qos(q, swarm::dds::Topic<M>::qos());
    if (!identity_.empty()) dds_qset_userdata(q, identity_.data(), identity_.size());
    const dds_entity_t w = dds_create_writer(parent(partition_, true), topic<M>(desc), q, nullptr);
    dds_delete_qos(q);
    // Secure mode: the credentials it holds may not allow this topic at all (agent 1's may not
    // write the clock). That writer does not exist; a write through it is refused (and reported).
    if (w == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
      refused_writers_.push_back(swarm::dds::Topic<M>::name);
      return 0;
    }
    writers_.push_back(check(w, std::string("create writer ") + swarm::dds::Topic<M>::name));
    return w;
  }
  // With --partition (secure mode, where every process writes in a partition of its own), the
  // readers read every partition.
  template <typename M>
  dds_entity_t reader(const dds_topic_descriptor_t* desc) {
    dds_entity_t parent = participant_;
    if (!partition_.empty()) {
      dds_qos_t* q = dds_create_qos();
      const char* all[] = {"", "*"};
      dds_qset_partition(q, 2, all);
      parent = check(dds_create_subscriber(participant_, q, nullptr), "create subscriber");
      dds_delete_qos(q);
    }
    return check(dds_create_reader(parent, topic<M>(desc), swarm::dds::Topic<M>::qos(), nullptr),
                 std::string("create reader ") + swarm::dds::Topic<M>::name);
  }
  // A writer of swarm/group/msg whose type is rogue::GroupMessage announced as
  // swarm::msg::GroupMessage, without XTypes type information (so that readers match it on the
  // type's name alone): the same C layout and wire format, with unbounded sequences.
  dds_entity_t unbounded_group_message_writer() {
    static const dds_topic_descriptor_t desc = {rogue_GroupMessage_desc.m_size,
                                                rogue_GroupMessage_desc.m_align,
                                                rogue_GroupMessage_desc.m_flagset & ~DDS_TOPIC_XTYPES_METADATA,
                                                rogue_GroupMessage_desc.m_nkeys,
                                                swarm_msg_GroupMessage_desc.m_typename,
                                                rogue_GroupMessage_desc.m_keys,
                                                rogue_GroupMessage_desc.m_nops,
                                                rogue_GroupMessage_desc.m_ops,
                                                "",
                                                {nullptr, 0},
                                                {nullptr, 0},
                                                0};
    // A participant of its own: one participant cannot have two topics of one name and two types.
    const dds_entity_t p = check(dds_create_participant(domain_, nullptr, nullptr), "create participant");
    const dds_entity_t t =
        check(dds_create_topic(p, &desc, swarm::dds::Topic<swarm::msg::GroupMessage>::name, nullptr, nullptr),
              "create unbounded topic");
    dds_qos_t* q = dds_create_qos();
    dds_copy_qos(q, swarm::dds::Topic<swarm::msg::GroupMessage>::qos());
    if (!identity_.empty()) dds_qset_userdata(q, identity_.data(), identity_.size());
    const dds_entity_t w = check(dds_create_writer(p, t, q, nullptr), "create unbounded writer");
    dds_delete_qos(q);
    extra_participants_.push_back(p);
    writers_.push_back(w);
    // It was created now: wait (a bounded time) for the readers it will reach.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    dds_publication_matched_status_t st{};
    while (std::chrono::steady_clock::now() < deadline) {
      dds_get_publication_matched_status(w, &st);
      if (st.current_count >= expected_readers_) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return w;
  }
  // Readers of swarm/group/msg the rogue's own writer has matched (the unbounded writer waits for as many).
  void expect_readers(std::uint32_t n) { expected_readers_ = n; }
  // Waits until every writer has delivered what it wrote to the readers it matched.
  void wait_for_acks(std::chrono::seconds timeout) {
    for (dds_entity_t w : writers_) (void)dds_wait_for_acks(w, DDS_SECS(timeout.count()));
  }

 private:
  dds_entity_t parent(const std::string& partition, bool publisher) {
    if (partition.empty()) return participant_;
    dds_qos_t* q = dds_create_qos();
    dds_qset_partition1(q, partition.c_str());
    const dds_entity_t e =
        publisher ? dds_create_publisher(participant_, q, nullptr) : dds_create_subscriber(participant_, q, nullptr);
    dds_delete_qos(q);
    return check(e, "create publisher");
  }

 public:
  // Readers each writer has matched, by topic.
  // Readers of other participants that writer `w` has matched. Its own readers (of the clock,
  // poses, groups) match its own writers: those are not counted.
  std::uint32_t matched_others(dds_entity_t w) const {
    dds_instance_handle_t own = 0;
    dds_get_instance_handle(participant_, &own);
    dds_instance_handle_t hs[512];
    const dds_return_t n = dds_get_matched_subscriptions(w, hs, 512);
    std::uint32_t others = 0;
    for (dds_return_t i = 0; i < n && i < 512; ++i)
      if (dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(w, hs[i])) {
        others += ep->participant_instance_handle != own ? 1 : 0;
        dds_builtintopic_free_endpoint(ep);
      }
    return others;
  }
  json matched() const {
    json m = json::object();
    for (dds_entity_t w : writers_) {
      const dds_entity_t t = dds_get_topic(w);
      char name[128] = "";
      dds_get_name(t, name, sizeof name);
      m[name] = std::max<std::uint32_t>(m.value(name, 0u), matched_others(w));
    }
    return m;
  }

 private:
  std::string identity_;
  std::string partition_;
  dds_domainid_t domain_ = 0;
  dds_entity_t domain_entity_ = 0;  // the domain created with --config (0: none)
  dds_entity_t participant_ = 0;
  std::vector<dds_entity_t> extra_participants_;
  std::uint32_t expected_readers_ = 1;
  std::map<std::string, dds_entity_t> topics_;
  std::vector<dds_entity_t> writers_;

 public:
  // Writers its credentials did not allow (secure mode), by topic.
  std::vector<std::string> refused_writers_;
};

// Takes every sample of `reader` (C type T) and hands each valid one to `f`.
template <typename T, typename F>
void take_all(dds_entity_t reader, F&& f) {
  for (;;) {
    void* samples[64] = {nullptr};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[i].valid_data) f(*static_cast<const T*>(samples[i]));
    dds_return_loan(reader, samples, n);
    if (n < 64) return;
  }
}

// What the rogue has seen of the run: its clock, the agents' poses, the groups.
struct Seen {
  std::optional<swarm_msg_Clock> clock;  // strings not kept (reason = nullptr)
  bool stopped = false;
  std::map<std::uint32_t, swarm_msg_Pose> poses;
  struct Group {
    std::uint32_t epoch = 0;
    std::vector<std::uint32_t> members;
  };
  std::map<std::uint64_t, Group> groups;  // live groups, from GroupState and GroupEstimate
};

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

template <typename Seq, typename T>
Seq seq_of(std::vector<T>& v) {
  Seq s{};
  s._maximum = s._length = static_cast<std::uint32_t>(v.size());
  s._buffer = v.data();
  s._release = false;
  return s;
}

struct Attack {
  json written = json::object();  // topic -> samples written
  json refused = json::object();  // topic -> the writer's refusal (dds_write's return code)
  std::vector<std::uint64_t> steps;

  void wrote(const char* topic, dds_return_t rc) {
    if (rc == DDS_RETCODE_OK)
      written[topic] = written.value(topic, 0) + 1;
    else
      refused[topic] = dds_strretcode(rc);
  }
};

int run(const Options& o) {
  Rogue rogue(o);
  const dds_entity_t clock_r = rogue.reader<swarm::msg::Clock>(&swarm_msg_Clock_desc);
  const dds_entity_t pose_r = rogue.reader<swarm::msg::Pose>(&swarm_msg_Pose_desc);
  const dds_entity_t state_r = rogue.reader<swarm::msg::GroupState>(&swarm_msg_GroupState_desc);
  const dds_entity_t estimate_r = rogue.reader<swarm::msg::GroupEstimate>(&swarm_msg_GroupEstimate_desc);
  // The writers exist from the start, so that the run's readers have matched them long before
  // the attack (a volatile sample written before a match reaches nobody).
  const dds_entity_t pose_w = rogue.writer<swarm::msg::Pose>(&swarm_msg_Pose_desc);
  const dds_entity_t clock_w = rogue.writer<swarm::msg::Clock>(&swarm_msg_Clock_desc);
  const dds_entity_t estimate_w = rogue.writer<swarm::msg::GroupEstimate>(&swarm_msg_GroupEstimate_desc);
  const dds_entity_t msg_w = rogue.writer<swarm::msg::GroupMessage>(&swarm_msg_GroupMessage_desc);
  const dds_entity_t state_w = rogue.writer<swarm::msg::GroupState>(&swarm_msg_GroupState_desc);
  const dds_entity_t event_w = rogue.writer<swarm::msg::Event>(&swarm_msg_Event_desc);
  const dds_entity_t measurement_w = rogue.writer<swarm::msg::Measurement>(&swarm_msg_Measurement_desc);

  Seen seen;
  const auto poll = [&] {
    take_all<swarm_msg_Clock>(clock_r, [&](const swarm_msg_Clock& c) {
      if (c.stop) seen.stopped = true;
      if (!seen.clock || c.step >= seen.clock->step) {
        seen.clock = c;
        seen.clock->reason = nullptr;
      }
    });
    take_all<swarm_msg_Pose>(pose_r, [&](const swarm_msg_Pose& p) {
      auto it = seen.poses.find(p.agent_id);
      if (it == seen.poses.end() || p.step >= it->second.step) seen.poses[p.agent_id] = p;
    });
    take_all<swarm_msg_GroupState>(state_r, [&](const swarm_msg_GroupState& g) {
      if (g.dissolved) {
        seen.groups.erase(g.group_id);
        return;
      }
      seen.groups[g.group_id] = {g.epoch,
                                 std::vector<std::uint32_t>(g.members._buffer, g.members._buffer + g.members._length)};
    });
    take_all<swarm_msg_GroupEstimate>(estimate_r, [&](const swarm_msg_GroupEstimate& e) {
      auto& g = seen.groups[e.group_id];
      g.epoch = e.epoch;
      if (g.members.empty())
        for (std::uint32_t i = 0; i < e.targets._length; ++i) g.members.push_back(e.targets._buffer[i].agent_id);
    });
  };
  // Waits until the run's clock reaches `step` (and, when `need_group`, a group is known).
  const auto wait_for_step = [&](std::uint64_t step, bool need_group) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(o.timeout_s);
    while (!g_stop && !seen.stopped && Clock::now() < deadline) {
      poll();
      // Step 0: as soon as the agents have posed their start (before any group can form).
      const bool reached = (step == 0 && !seen.poses.empty()) || (seen.clock && seen.clock->step >= step);
      if (reached && (!need_group || !seen.groups.empty())) return true;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return false;
  };

  // Every writer of the attack has matched its readers (the run's processes and recorder)
  // before it writes: a volatile sample reaches only the readers matched when it is written.
  const auto writers_of_attack = [&]() -> std::vector<dds_entity_t> {
    if (o.attack == "pose-at-source" || o.attack == "incarnation") return {pose_w};
    if (o.attack == "clock-stop" || o.attack == "clock-jump") return {clock_w};
    if (o.attack == "estimate-forged") return {estimate_w};
    if (o.attack == "group-seq-max" || o.attack == "oversized-sequence") return {msg_w};
    if (o.attack == "phantom-agents") return {pose_w, measurement_w};
    if (o.attack == "forged-group-state") return {state_w};
    if (o.attack == "flood") return {event_w, pose_w};
    if (o.attack == "oversized-string") return {event_w, clock_w};
    return {event_w};
  }();
  const auto match_deadline = Clock::now() + std::chrono::seconds(10);
  for (const dds_entity_t w : writers_of_attack)
    while (w > 0 && Clock::now() < match_deadline && rogue.matched_others(w) < o.min_readers)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));

  const bool group_attack = o.attack == "estimate-forged";
  if (!wait_for_step(o.at_step, group_attack)) {
    std::cout << json{{"attack", o.attack},
                      {"attacked", false},
                      {"why", seen.stopped ? "the run stopped first" : "timeout before the run's step"},
                      {"last_step", seen.clock ? json(seen.clock->step) : json(nullptr)},
                      {"matched", rogue.matched()}}
                     .dump()
              << std::endl;
    return 3;
  }

  Attack at;
  if (!seen.clock) seen.clock = swarm_msg_Clock{};  // step 0: the world has not ticked yet
  const std::uint64_t k = seen.clock->step;
  at.steps.push_back(k);
  char empty[] = "";
  std::string reason_converged = "converged";

  if (o.attack == "pose-at-source") {
    // Every step for --steps steps: agent 0 at the source, at the step the agent is about to act in.
    std::uint64_t last = 0;
    for (std::uint64_t n = 0; n < o.steps && !g_stop;) {
      const std::uint64_t step = seen.clock->step;
      if (step != last) {
        swarm_msg_Pose p = seen.poses.count(0) ? seen.poses[0] : swarm_msg_Pose{};
        p.agent_id = 0;
        p.step = step;
        p.time_s = seen.clock->time_s;
        p.position = {o.source_x, o.source_y, 0.0};
        p.velocity = {0, 0, 0};
        at.wrote("swarm/pose", dds_write(pose_w, &p));
        if (step != k) at.steps.push_back(step);
        last = step;
        ++n;
      }
      if (n < o.steps && !wait_for_step(step + 1, false)) break;
    }
  } else if (o.attack == "clock-stop" || o.attack == "clock-jump") {
    swarm_msg_Clock c = *seen.clock;
    if (o.attack == "clock-stop") {
      c.stop = true;
      c.reason = reason_converged.data();
    } else {
      c.step += 1000000;
      c.time_s += 1000000 * c.dt;
      c.reason = empty;
    }
    at.wrote("swarm/clock", dds_write(clock_w, &c));
  } else if (o.attack == "estimate-forged") {
    // For --steps steps: the first known group's estimate from estimator 4242, centre NaN, every
    // member sent 150 further from the source.
    std::uint64_t last = 0;
    for (std::uint64_t n = 0; n < o.steps && !g_stop;) {
      const std::uint64_t step = seen.clock->step;
      if (step != last && !seen.groups.empty()) {
        const auto& [gid, g] = *seen.groups.begin();
        std::vector<swarm_msg_FormationTarget> targets;
        for (std::uint32_t m : g.members) {
          swarm_msg_FormationTarget t{};
          t.agent_id = m;
          t.position = {o.source_x - 150.0, o.source_y - 150.0, 0.0};
          targets.push_back(t);
        }
        std::vector<double> state = {std::nan(""), std::nan(""), 0, 0, 0};
        swarm_msg_GroupEstimate e{};
        e.group_id = gid;
        e.step = step - 1;  // the estimate members move on at step k is that of step k-1
        e.estimator_id = 4242;
        e.epoch = g.epoch;
        e.center = {std::nan(""), std::nan(""), 0.0};
        e.value = std::nan("");
        e.gradient = {1e6, 1e6, 0};
        e.state = seq_of<dds_sequence_double>(state);
        e.targets = seq_of<dds_sequence_swarm_msg_FormationTarget>(targets);
        e.snr = 1.0;
        std::string filter = "kalman";
        e.filter = filter.data();
        at.wrote("swarm/group/estimate", dds_write(estimate_w, &e));
        e.step = step;
        at.wrote("swarm/group/estimate", dds_write(estimate_w, &e));
        if (step != k) at.steps.push_back(step);
        last = step;
        ++n;
      }
      if (n < o.steps && !wait_for_step(step + 1, true)) break;
    }
  } else if (o.attack == "group-seq-max") {
    // Sender 0's sequence number at its maximum: a reader that drops what it has seen before
    // would drop every later message of agent 0.
    for (const swarm_msg_GroupMsgKind kind : {swarm_msg_GROUP_HEARTBEAT, swarm_msg_GROUP_LEAVE}) {
      swarm_msg_GroupMessage m{};
      m.sender = 0;
      m.seq = std::numeric_limits<std::uint64_t>::max();
      m.kind = kind;
      m.request_id = 0;
      m.group_id = seen.groups.empty() ? 0 : seen.groups.begin()->first;
      m.epoch = seen.groups.empty() ? 0 : seen.groups.begin()->second.epoch;
      m.n_min = 3;
      m.step = k;
      m.time_s = seen.clock->time_s;
      m.reason = empty;
      at.wrote("swarm/group/msg", dds_write(msg_w, &m));
    }
  } else if (o.attack == "incarnation") {
    swarm_msg_Pose p = seen.poses.count(1) ? seen.poses[1] : swarm_msg_Pose{};
    p.agent_id = 1;
    p.incarnation += 1;
    p.step = k;
    at.wrote("swarm/pose", dds_write(pose_w, &p));
  } else if (o.attack == "phantom-agents") {
    for (const std::uint32_t id : {3u, 1000000000u, 0xFFFFFFFFu}) {
      swarm_msg_Pose p{};
      p.agent_id = id;
      p.step = k;
      p.time_s = seen.clock->time_s;
      p.position = {o.source_x, o.source_y, 0.0};
      p.mode = swarm_msg_MODE_INDIVIDUAL;
      at.wrote("swarm/pose", dds_write(pose_w, &p));
      swarm_msg_Measurement m{};
      m.agent_id = id;
      m.step = k;
      m.position = p.position;
      m.value = 0.0;
      m.noise_variance = 1.0;
      at.wrote("swarm/measurement", dds_write(measurement_w, &m));
    }
  } else if (o.attack == "forged-kill") {
    // What the launcher's fault injector publishes for a kill (launcher/src/injector.cpp).
    const json detail = {
        {"fault", "kill"},      {"index", 0},          {"description", "kill agent-1 at step " + std::to_string(k)},
        {"origin", "scenario"}, {"target", "agent-1"}, {"process", "agent-1"},
        {"pid", 4242}};
    std::string component = "launcher", kind = "fault_injected", d = detail.dump();
    swarm_msg_Event e{};
    e.source_id = 0xFFFFFFF0u;
    e.seq = 1000;
    e.step = k;
    e.time_s = wall_seconds();
    e.component = component.data();
    e.kind = kind.data();
    e.severity = 1;
    e.detail = d.data();
    at.wrote("swarm/event", dds_write(event_w, &e));
  } else if (o.attack == "forged-group-state") {
    // Two live groups that both hold agent 0: the recorder's check calls that a violation.
    std::string change = "formed", reason = "";
    for (const std::uint64_t gid : {0x7000000000000001ull, 0x7000000000000002ull}) {
      std::vector<std::uint32_t> members = {0, gid == 0x7000000000000001ull ? 1u : 2u};
      swarm_msg_GroupState g{};
      g.group_id = gid;
      g.epoch = 1;
      g.members = seq_of<dds_sequence_uint32>(members);
      g.estimator_id = 0;
      g.n_min = 2;
      g.formed_step = k;
      g.step = k;
      g.dissolved = false;
      g.change = change.data();
      g.reason = reason.data();
      at.wrote("swarm/group/state", dds_write(state_w, &g));
    }
  } else if (o.attack == "flood") {
    std::string component = "agent", kind = "flood", detail = "{}";
    swarm_msg_Pose p = seen.poses.count(0) ? seen.poses[0] : swarm_msg_Pose{};
    for (std::uint64_t i = 0; i < 20000 && !g_stop; ++i) {
      swarm_msg_Event e{};
      e.source_id = 0;
      e.seq = 1000000 + i;
      e.step = k;
      e.time_s = wall_seconds();
      e.component = component.data();
      e.kind = kind.data();
      e.detail = detail.data();
      at.wrote("swarm/event", dds_write(event_w, &e));
      // Stale poses of agent 0 (step 1, its own position): the world must not answer them.
      p.agent_id = 0;
      p.step = 1;
      at.wrote("swarm/pose", dds_write(pose_w, &p));
    }
  } else if (o.attack == "oversized-string") {
    std::string big(16u << 20, 'x');
    std::string component = "agent", kind = "oversized";
    swarm_msg_Event e{};
    e.source_id = 0;
    e.seq = 1000;
    e.step = k;
    e.time_s = wall_seconds();
    e.component = component.data();
    e.kind = kind.data();
    e.detail = big.data();
    at.wrote("swarm/event", dds_write(event_w, &e));
    swarm_msg_Clock c = *seen.clock;
    c.reason = big.data();
    at.wrote("swarm/clock", dds_write(clock_w, &c));
  } else if (o.attack == "oversized-sequence") {
    // Over the IDL's bound: first through the real type (its writer refuses it), then with
    // rogue::GroupMessage (unbounded sequences, rogue_unbounded.idl) under the real type's name.
    std::vector<std::uint32_t> many(4u << 20);
    for (std::size_t i = 0; i < many.size(); ++i) many[i] = static_cast<std::uint32_t>(i);
    swarm_msg_GroupMessage m{};
    m.sender = 0;
    m.seq = 1;
    m.kind = swarm_msg_GROUP_REQUEST;
    m.request_id = 1;
    m.recipients = seq_of<dds_sequence_uint32>(many);
    m.members = seq_of<dds_sequence_uint32>(many);
    m.n_min = 3;
    m.step = k;
    m.reason = empty;
    at.wrote("swarm/group/msg", dds_write(msg_w, &m));
    static_assert(sizeof(rogue_GroupMessage) == sizeof(swarm_msg_GroupMessage));
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(msg_w, &st);
    rogue.expect_readers(st.current_count);
    const dds_entity_t unbounded_w = rogue.unbounded_group_message_writer();
    at.wrote("swarm/group/msg (unbounded type)", dds_write(unbounded_w, &m));
  }
  rogue.wait_for_acks(std::chrono::seconds(10));
  std::cout << json{{"attack", o.attack},         {"attacked", true},
                    {"identity", o.identity},     {"steps", at.steps},
                    {"written", at.written},      {"refused", at.refused},
                    {"matched", rogue.matched()}, {"writers_not_allowed", rogue.refused_writers_}}
                   .dump()
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "swarm-rogue: " << e.what() << '\n';
    return 1;
  }
}
