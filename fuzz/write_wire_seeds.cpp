// Writes the wire fuzzer's seeds into DIR: for every topic, a sample as a 4-agent lock-step run
// writes it (values like those of tests/sim and a bowl run's run.db) from the writer allowed to
// write it, and the hostile peer's attacks (tests/hostile: forged pose of another agent, clock stop and jump, NaN
// group estimate, group seq 2^64-1, incarnation + 1, phantom agents, oversized strings), each
// serialized the way a Cyclone writer sends it. Usage: write_wire_seeds DIR
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "wire_codec.hpp"
#include "wire_input.hpp"

namespace {

using namespace swarm;
using fuzz::Topic;

constexpr msg::Step kStep = 42;

msg::Pose pose(msg::AgentId a) {
  msg::Pose p;
  p.agent_id = a;
  p.incarnation = 0;
  p.step = kStep;
  p.time_s = 4.2;
  p.position = Vec3(3.1 + a, 4.7, 0.0);
  p.velocity = Vec3(0.4, 0.3, 0.0);
  p.heading = 0.64;
  p.mode = msg::Mode::Individual;
  return p;
}
msg::Reading reading(msg::AgentId a) {
  msg::Reading r;
  r.agent_id = a;
  r.step = kStep;
  r.deliver_step = kStep + 1;
  r.position = Vec3(3.1 + a, 4.7, 0.0);
  r.value = 61.3;
  r.taken_time_s = 4.2;
  r.delivered_time_s = 4.21;
  r.latency_ms = 10;
  return r;
}
msg::Measurement measurement(msg::AgentId a) {
  msg::Measurement m;
  m.agent_id = a;
  m.step = kStep;
  m.position = Vec3(3.1 + a, 4.7, 0.0);
  m.value = 61.3;
  m.noise_variance = 0.01;
  m.group_id = 7;
  m.bearings = {0.5, -1.2};
  return m;
}
msg::Clock clock_at(msg::Step k) {
  msg::Clock c;
  c.world_id = 0;
  c.step = k;
  c.time_s = 0.1 * static_cast<double>(k);
  c.dt = 0.1;
  c.live_agents = 4;
  c.lockstep = true;
  return c;
}
msg::GroupMessage group_msg(msg::AgentId a, std::uint64_t seq) {
  msg::GroupMessage g;
  g.sender = a;
  g.seq = seq;
  g.kind = msg::GroupMsgKind::Request;
  g.request_id = (static_cast<std::uint64_t>(a) << 32) | 1;
  g.members = {0, 1, 2};
  g.n_min = 3;
  g.step = kStep;
  g.time_s = 4.2;
  g.reason = "razumikhin";
  return g;
}
msg::GroupState group_state() {
  msg::GroupState s;
  s.group_id = 7;
  s.epoch = 1;
  s.members = {0, 1, 2};
  s.estimator_id = 0;
  s.n_min = 3;
  s.formed_step = kStep - 2;
  s.step = kStep;
  s.change = "formed";
  return s;
}
msg::GroupEstimate estimate(double centre_x) {
  msg::GroupEstimate e;
  e.group_id = 7;
  e.step = kStep;
  e.estimator_id = 0;
  e.epoch = 1;
  e.center = Vec3(centre_x, 5.0, 0.0);
  e.value = 60.0;
  e.gradient = Vec3(-13.0, -10.0, 0.0);
  e.state = {60.0, -13.0, -10.0};
  e.covariance = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  e.hessian = {2, 0, 0, 4};
  for (msg::AgentId a = 0; a < 3; ++a) e.targets.push_back(msg::FormationTarget{a, Vec3(4.0 + 0.2 * a, 5.0, 0.0)});
  e.snr = 12.5;
  e.filter = "kalman";
  return e;
}
msg::SwitchRequest switch_request(msg::AgentId a) {
  msg::SwitchRequest s;
  s.agent_id = a;
  s.step = kStep;
  s.from = msg::Mode::Individual;
  s.to = msg::Mode::Cooperative;
  s.n_min = 3;
  s.position = Vec3(3.1, 4.7, 0.0);
  s.reason = "razumikhin";
  return s;
}
msg::Event event(std::uint32_t source, std::uint64_t seq) {
  msg::Event e;
  e.source_id = source;
  e.seq = seq;
  e.step = kStep;
  e.time_s = 4.2;
  e.component = "agent";
  e.kind = "mode_switch";
  e.severity = 0;
  e.detail = R"({"from":"individual","to":"cooperative"})";
  return e;
}
msg::TargetState target() {
  msg::TargetState t;
  t.target_id = 0;
  t.step = kStep;
  t.position = Vec3(3.0, 3.0, 0.0);
  t.velocity = Vec3(0.1, 0.0, 0.0);
  return t;
}
msg::PublisherReport report(const std::string& process) {
  msg::PublisherReport r;
  r.process = process;
  r.pid = 4242;
  r.counts = {msg::TopicCount{"swarm/pose", 500, 0, 0}, msg::TopicCount{"swarm/reading", 0, 500, 0}};
  return r;
}

class Seeds {
 public:
  explicit Seeds(std::filesystem::path dir) : dir_(std::move(dir)) {}
  // One seed: a 4-agent lock-step run of 500 steps at step kStep, then the records.
  template <typename... R>
  void add(const std::string& name, R... records) {
    fuzz::InputWriter w;
    fuzz::RunHeader run;
    run.agents = 4;
    run.max_steps = 500;
    run.clock_known = true;
    run.lockstep = true;
    run.clock_step = kStep;
    fuzz::write_run(w, run);
    (fuzz::write_record(w, records), ...);
    std::ofstream out(dir_ / (name + ".bin"), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(w.data().data()), static_cast<std::streamsize>(w.data().size()));
    if (out) ++written_;
  }
  int written() const { return written_; }

 private:
  std::filesystem::path dir_;
  int written_ = 0;
};

template <typename M>
fuzz::Record rec(Topic t, int slot, const std::string& identity, const M& m) {
  return fuzz::Record{t, slot, identity, fuzz::to_cdr(m)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(argv[1], ec);
  Seeds seeds(argv[1]);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // What a run writes, topic by topic, from the writer allowed to write it.
  seeds.add("pose", rec(Topic::pose, 0, "agent-1", pose(1)), rec(Topic::pose, 0, "agent-1", pose(1)));
  seeds.add("presence", rec(Topic::presence, 0, "coordinator-2", pose(2)));
  seeds.add("reading", rec(Topic::reading, 0, "field_service", reading(1)));
  seeds.add("measurement", rec(Topic::measurement, 0, "agent-1", measurement(1)));
  seeds.add("clock", rec(Topic::clock, 0, "field_service", clock_at(kStep + 1)),
            rec(Topic::clock, 0, "field_service", clock_at(kStep + 2)));
  seeds.add("group_msg", rec(Topic::group_msg, 0, "agent-0", group_msg(0, 1)),
            rec(Topic::group_msg, 0, "agent-0", group_msg(0, 2)));
  seeds.add("group_state", rec(Topic::group_state, 0, "agent-0", group_state()));
  seeds.add("group_estimate", rec(Topic::group_estimate, 0, "agent-0", estimate(4.2)));
  seeds.add("switch", rec(Topic::switch_request, 0, "agent-1", switch_request(1)));
  seeds.add("event", rec(Topic::event, 0, "agent-1", event(2, 1)), rec(Topic::event, 0, "agent-1", event(2, 2)));
  seeds.add("target", rec(Topic::target, 0, "field_service", target()));
  seeds.add("report", rec(Topic::report, 0, "recorder", report("recorder")));
  seeds.add(
      "a_step", rec(Topic::clock, 0, "field_service", clock_at(kStep + 1)), rec(Topic::pose, 1, "agent-0", pose(0)),
      rec(Topic::reading, 0, "field_service", reading(0)), rec(Topic::measurement, 1, "agent-0", measurement(0)),
      rec(Topic::group_estimate, 1, "agent-0", estimate(4.2)), rec(Topic::event, 2, "launcher", event(0xFFFFFFF0u, 1)));

  // The hostile peer's attacks (tests/hostile/rogue.cpp).
  msg::Pose at_source = pose(0);
  at_source.position = Vec3(10, 10, 0);
  seeds.add("attack_forged_pose", rec(Topic::pose, 0, "agent-1", at_source), rec(Topic::pose, 1, "", at_source));
  msg::Clock stop = clock_at(kStep + 1);
  stop.stop = true;
  stop.reason = "converged";
  seeds.add("attack_clock_stop", rec(Topic::clock, 0, "agent-2", stop), rec(Topic::clock, 1, "", stop));
  seeds.add("attack_clock_jump", rec(Topic::clock, 0, "field_service", clock_at(kStep + 1000000)));
  seeds.add("attack_nan_estimate", rec(Topic::group_estimate, 0, "agent-0", estimate(nan)));
  msg::GroupEstimate unknown = estimate(4.2);
  unknown.estimator_id = 9;
  seeds.add("attack_unknown_estimator", rec(Topic::group_estimate, 0, "agent-9", unknown));
  seeds.add("attack_group_seq",
            rec(Topic::group_msg, 0, "agent-0", group_msg(0, std::numeric_limits<std::uint64_t>::max())),
            rec(Topic::group_msg, 0, "agent-0", group_msg(0, 1)));
  msg::Pose next = pose(1);
  next.incarnation = 1;
  seeds.add("attack_incarnation", rec(Topic::pose, 0, "agent-1", next), rec(Topic::pose, 1, "agent-1", pose(1)));
  seeds.add("attack_phantoms", rec(Topic::pose, 0, "agent-3", pose(3)),
            rec(Topic::pose, 1, "agent-1000000000", pose(1000000000)),
            rec(Topic::pose, 2, "agent-4294967295", pose(4294967295u)));
  msg::Event big = event(2, 1);
  big.detail.assign(70000, 'x');
  seeds.add("attack_oversized", rec(Topic::event, 0, "agent-1", big));
  msg::Event forged = event(0, 1);
  forged.kind = "fault_injected";
  seeds.add("attack_forged_event", rec(Topic::event, 0, "agent-1", forged),
            rec(Topic::report, 1, "agent-1", report("agent-2")));

  if (seeds.written() == 0) {
    std::fprintf(stderr, "write_wire_seeds: cannot write into %s\n", argv[1]);
    return 1;
  }
  return 0;
}
