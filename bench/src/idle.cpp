#include "idle.hpp"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <vector>

#include "swarm/dds/topics.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::bench {
using Clock = std::chrono::steady_clock;

namespace {
// CPU seconds (user + system) a process has used so far, from /proc/PID/stat; -1 when it is gone.
double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  const std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (stat.rfind(')') == std::string::npos) return -1.0;
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));  // after "pid (comm) "
  const std::vector<std::string> fields{std::istream_iterator<std::string>(rest), {}};
  if (fields.size() < 13) return -1.0;
  return static_cast<double>(std::stoll(fields[11]) + std::stoll(fields[12])) /
         static_cast<double>(::sysconf(_SC_CLK_TCK));
}
}  // namespace

nlohmann::json waiting_agent_cpu(const std::string& bin, const std::string& dir, const std::string& scenario,
                                 const std::string& dds_uri, double seconds) {
  const runtime::DomainLease lease;
  const std::string domain = std::to_string(lease.domain());
  dds::ParticipantOptions po;
  po.domain = static_cast<dds_domainid_t>(lease.domain());
  po.config = dds_uri;
  dds::Participant p(po);
  dds::Reader<msg::Pose> poses(p);
  dds::Reader<msg::Clock> clock(p);
  launcher::Supervisor sup;
  const auto child = [&](const std::string& name, std::vector<std::string> argv) {
    launcher::ChildSpec c;
    c.name = name;
    c.argv = std::move(argv);
    for (const std::string& a :
         {std::string("--scenario"), scenario, std::string("--run-dir"), dir, std::string("--domain"), domain})
      c.argv.push_back(a);
    c.stdout_path = dir + "/" + name + ".out";
    c.stderr_path = dir + "/" + name + ".err";
    c.env = {"CYCLONEDDS_URI=" + dds_uri};
    return c;
  };
  sup.start(child("idle-field_service", {bin + "/swarm-field-service", "--start-timeout", "300"}));
  const pid_t agent = sup.start(child("idle-agent-0", {bin + "/swarm-agent", "--id", "0"}));
  // Agent 0 is up (its start pose) and the world's clock has gone out since (it repeats at least
  // once a second while it waits), so the agent has heard the world and waits for its first step.
  bool up = false, clocked = false;
  for (const auto deadline = Clock::now() + std::chrono::seconds(60); !(up && clocked) && Clock::now() < deadline;) {
    for (const auto& s : poses.take()) up = up || (s.valid && s.data.agent_id == 0);
    for (const auto& s : clock.take()) clocked = clocked || (up && s.valid);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!(up && clocked)) return {{"error", "agent 0 or the world did not come up in 60 s (see " + dir + ")"}};
  const double cpu0 = cpu_seconds(agent);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));  // the measurement's window
  const double cpu1 = cpu_seconds(agent);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  sup.stop_all(std::chrono::milliseconds(3000));
  if (cpu0 < 0.0 || cpu1 < 0.0) return {{"error", "agent 0 exited while it waited (see " + dir + ")"}};
  return {{"cpu_s", cpu1 - cpu0}, {"wall_s", wall}, {"cpu_per_s", (cpu1 - cpu0) / wall}};
}

}  // namespace swarm::bench
