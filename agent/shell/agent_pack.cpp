// Pack mode: K AgentShells on one DDS participant, one thread each. See agent_pack.hpp.
#include "swarm/agent/agent_pack.hpp"

#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::agent {

namespace {
AgentShell::Halt read_halt(const std::string& path) {
  std::ifstream f(path);
  std::string word;
  if (!(f >> word)) return AgentShell::Halt::Run;
  if (word == "kill") return AgentShell::Halt::Kill;
  if (word == "pause") return AgentShell::Halt::Pause;
  return AgentShell::Halt::Run;
}

// Whether the halt files may have changed since the last look: the launcher writes each one with a
// rename into RUN_DIR/control/halt, which changes the folder's modification time. Reading K files
// every 5 ms was about 1,000 file opens per 5 ms at 1,000 agents (`perf`: path lookups beside the
// DDS work). The folder's time moves in the kernel's coarse clock ticks, so two changes within
// one tick show one time: the files are read again while the time is recent (kRecentNs).
class HaltWatch {
 public:
  explicit HaltWatch(std::string dir) : dir_(std::move(dir)) {}
  bool changed() {
    struct stat st {};
    if (::stat(dir_.c_str(), &st) != 0) return false;  // no folder yet: no halt
    const std::int64_t mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
    timespec now{};
    ::clock_gettime(CLOCK_REALTIME, &now);
    const std::int64_t now_ns = static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
    const bool changed = mtime_ns != last_ns_ || now_ns - mtime_ns < kRecentNs;
    last_ns_ = mtime_ns;
    return changed;
  }

 private:
  static constexpr std::int64_t kRecentNs = 200'000'000;
  std::string dir_;
  std::int64_t last_ns_ = -1;
};
}  // namespace

int run_pack(const scenario::Scenario& sc, const PackOptions& o, const std::shared_ptr<spdlog::logger>& log) {
  if (o.ids.empty()) throw std::invalid_argument("a pack needs at least one agent id");
  // The pack's participant: no endpoints of its own (each agent's view creates them); its lease
  // is every agent's.
  dds::Participant host(dds::ParticipantOptions{dds::default_domain(),
                                                {},
                                                {},
                                                "agent-" + std::to_string(o.ids.front()),
                                                static_cast<std::uint32_t>(sc.agents.count),
                                                sc.stop.max_steps});
  struct Member {
    msg::AgentId id = 0;
    std::unique_ptr<AgentShell> shell;
    std::thread thread;
    std::atomic<bool> done{false};
    int rc = 0;
    AgentShell::Halt halt = AgentShell::Halt::Run;
  };
  std::vector<std::unique_ptr<Member>> pack;
  for (const msg::AgentId id : o.ids) {
    auto m = std::make_unique<Member>();
    m->id = id;
    const std::string name = "agent-" + std::to_string(id);
    auto agent_log = runtime::setup_logging({name, o.run_dir + "/" + name + ".log", o.log_level, false});
    AgentShellOptions so{id,           o.incarnation, o.run_dir, o.world_timeout_s,
                         std::nullopt, std::nullopt,  &host,     o.ids.size()};
    if (const auto it = o.scripted.find(id); it != o.scripted.end()) so.scripted = it->second;
    m->shell = std::make_unique<AgentShell>(sc, so, agent_log);
    pack.push_back(std::move(m));
  }
  std::mutex shells;  // a killed agent's shell is deleted while a stop may wake the others
  runtime::set_stop_callback([&pack, &shells](int) {
    std::lock_guard lock(shells);
    for (auto& m : pack)
      if (m->shell) m->shell->interrupt();
  });
  log->info("pack of {} agents ({}..{}) on one participant", pack.size(), o.ids.front(), o.ids.back());
  for (auto& m : pack)
    m->thread = std::thread([p = m.get(), log] {
      try {
        p->rc = p->shell->run();
      } catch (const std::exception& e) {
        log->error("agent {}: {}", p->id, e.what());
        p->rc = runtime::kExitFailure;
      }
      p->done.store(true);
    });
  // Watch the halt files until every agent has ended.
  HaltWatch halts(std::filesystem::path(runtime::halt_file(o.run_dir, "agent-0")).parent_path().string());
  std::size_t running = pack.size();
  while (running > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const bool look = halts.changed();
    running = 0;
    for (auto& m : pack) {
      if (m->done.load()) {
        if (m->thread.joinable()) {
          m->thread.join();
          // A killed agent: deleting its shell deletes its writers, whose instances are disposed.
          if (m->rc == AgentShell::kHalted) {
            log->info("agent {} halted (killed); its pack goes on", m->id);
            std::lock_guard lock(shells);
            m->shell.reset();
          }
        }
        continue;
      }
      ++running;
      if (!look) continue;
      const AgentShell::Halt h = read_halt(runtime::halt_file(o.run_dir, "agent-" + std::to_string(m->id)));
      if (h != m->halt) {
        log->info("agent {}: {}", m->id,
                  h == AgentShell::Halt::Kill    ? "kill"
                  : h == AgentShell::Halt::Pause ? "pause"
                                                 : "run");
        m->halt = h;
        m->shell->halt(h);
        m->shell->interrupt();
      }
    }
  }
  int rc = runtime::kExitOk;
  for (auto& m : pack)
    if (m->rc != runtime::kExitOk && m->rc != AgentShell::kHalted && rc == runtime::kExitOk) rc = m->rc;
  runtime::set_stop_callback({});
  pack.clear();  // the agents' views and endpoints before the host participant
  return rc;
}

}  // namespace swarm::agent
