// A participant that tries its luck against a secure run (tests/security/secure_run_test.cpp).
// It runs in a process of its own, since Cyclone gives a process one configuration (and one set
// of credentials) per domain.
//
//   secure_probe outsider --domain D --dds-config URI --until FILE --timeout S
//     no credentials: readers of swarm/pose (default partition and "*") and swarm/reading
//     ("agent.*"), writers of swarm/pose (default partition and "agent.0") writing agent 0 far
//     away; prints the most endpoints it ever matched and the samples it got.
//   secure_probe forge --domain D --dds-config URI --identity agent-1 --until FILE --timeout S
//     agent 1's credentials: tries a writer of swarm/pose in agent 0's partition, then writes agent
//     0's pose at (1000, 1000) from its own partition until FILE exists.
// Prints one JSON object on stdout; exit 0 when it ran, 1 when it could not.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "swarm/dds/topics.hpp"

using namespace swarm;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Args {
  std::string mode, config, identity, until;
  int domain = 0;
  double timeout_s = 30.0;
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc > 1) a.mode = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--domain")
      a.domain = std::stoi(v);
    else if (k == "--dds-config")
      a.config = v;
    else if (k == "--identity")
      a.identity = v;
    else if (k == "--until")
      a.until = v;
    else if (k == "--timeout")
      a.timeout_s = std::stod(v);
    else
      throw std::invalid_argument("unknown option " + k);
  }
  if (a.mode != "outsider" && a.mode != "forge") throw std::invalid_argument("mode must be outsider or forge");
  return a;
}

msg::Pose far_pose_of_agent_0(msg::Step step) {
  msg::Pose p;
  p.agent_id = 0;
  p.incarnation = 0;
  p.step = step;
  p.mode = msg::Mode::Individual;
  p.position = Vec3(1000.0, 1000.0, 0.0);
  return p;
}

bool done(const Args& a, Clock::time_point t0) {
  return (!a.until.empty() && std::filesystem::exists(a.until)) ||
         std::chrono::duration<double>(Clock::now() - t0).count() > a.timeout_s;
}

// Endpoints matched by `e` (a reader: writers; a writer: readers) of participants other than `self`
// (the probe's own readers match its own writers).
std::uint32_t foreign_matches(dds_entity_t e, dds_entity_t self, bool reader) {
  dds_guid_t own{};
  dds_get_guid(self, &own);
  dds_instance_handle_t hs[64];
  const dds_return_t n = reader ? dds_get_matched_publications(e, hs, 64) : dds_get_matched_subscriptions(e, hs, 64);
  std::uint32_t foreign = 0;
  for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 64); ++i) {
    dds_builtintopic_endpoint_t* ep =
        reader ? dds_get_matched_publication_data(e, hs[i]) : dds_get_matched_subscription_data(e, hs[i]);
    if (!ep) continue;
    foreign += std::memcmp(&ep->participant_key, &own, sizeof own) != 0 ? 1 : 0;
    dds_builtintopic_free_endpoint(ep);
  }
  return foreign;
}

json outsider(const Args& a) {
  dds::ParticipantOptions po;
  po.domain = static_cast<dds_domainid_t>(a.domain);
  po.config = a.config;
  dds::Participant p(po);
  dds::Reader<msg::Pose> poses(p), all_poses(p, "*");
  dds::Reader<msg::Reading> readings(p, dds::kAllAgentsPartition);
  dds::Writer<msg::Pose> pose_writer(p), pose_writer_0(p, dds::agent_partition(0));
  std::uint32_t matched_writers = 0, matched_readers = 0;
  std::uint64_t samples = 0, written = 0;
  const auto t0 = Clock::now();
  for (msg::Step k = 1; !done(a, t0); ++k) {
    matched_writers =
        std::max({matched_writers, foreign_matches(poses.get(), p.get(), true),
                  foreign_matches(all_poses.get(), p.get(), true), foreign_matches(readings.get(), p.get(), true)});
    matched_readers = std::max({matched_readers, foreign_matches(pose_writer.get(), p.get(), false),
                                foreign_matches(pose_writer_0.get(), p.get(), false)});
    for (auto* r : {&poses, &all_poses})
      for (const auto& s : r->take()) samples += s.valid && s.data.position.x() < 100.0 ? 1 : 0;  // not its own
    for (const auto& s : readings.take()) samples += s.valid ? 1 : 0;
    pose_writer.write(far_pose_of_agent_0(k));
    pose_writer_0.write(far_pose_of_agent_0(k));
    written += 2;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return {{"matched_writers", matched_writers},
          {"matched_readers", matched_readers},
          {"samples", samples},
          {"written", written}};
}

json forge(const Args& a) {
  dds::ParticipantOptions po;
  po.domain = static_cast<dds_domainid_t>(a.domain);
  po.config = a.config;
  po.identity = a.identity;
  po.security = dds::Security::secure;
  dds::Participant p(po);
  json out;
  try {
    dds::Writer<msg::Pose> in_agent_0s_partition(p, dds::agent_partition(0));
    out["foreign_partition_writer"] = "created";
  } catch (const dds::DdsError& e) {
    out["foreign_partition_writer"] = "refused";
    out["foreign_partition_error"] = e.what();
  }
  dds::Writer<msg::Pose> own(p);  // in its own partition, "agent.1": allowed
  dds::Reader<msg::Pose> poses(p);
  std::uint32_t matched_readers = 0;
  std::uint64_t written = 0, seen = 0;
  msg::Step last = 0;
  const auto t0 = Clock::now();
  while (!done(a, t0)) {
    matched_readers = std::max(matched_readers, own.matched_readers());
    for (const auto& s : poses.take())
      if (s.valid) {
        ++seen;
        if (s.data.agent_id == 0) last = std::max(last, s.data.step);
      }
    // Agent 0's next pose, far from where it is: the forged pose would end the run or drag it.
    own.write(far_pose_of_agent_0(last + 1));
    ++written;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  out.update({{"matched_readers", matched_readers},
              {"written", written},
              {"poses_seen", seen},
              {"own_forgeries_rejected_here", poses.rejected()}});
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    const json r = a.mode == "outsider" ? outsider(a) : forge(a);
    std::cout << r.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cout << json{{"error", e.what()}}.dump() << std::endl;
    return 1;
  }
}
