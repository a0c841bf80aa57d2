#pragma once
// Pack mode (`swarm run --agents-per-process K`, docs/ARCHITECTURE.md "Pack mode"): K agents in
// one process, on one DDS participant. Each agent is an AgentShell of its own (its driver, its
// logic, its group service, its readers and writers, its log and report), run on a thread of its
// own, exactly as in a process of its own; only the DDS participant is shared, through a view per
// agent that announces the agent's identity ("agent-N") in the USER_DATA of everything it creates,
// and with it the readers of the topics every agent reads from every other (dds::Sharing::pack:
// one DDS reader per pack, a copy of each sample for each agent's view, checked by the view).
// So every writer still maps to its agent, and the world, the recorder, the observer and the
// ingress checks see the same topics, partitions, keys and identities as in an unpacked run.
//
// Faults on one agent of the pack (kill, pause, resume) come from the launcher as a line in
// RUN_DIR/control/halt/agent-N (runtime::halt_file: "kill", "pause" or "run"), which the pack's main thread watches:
// that agent stops (its thread ends, its writers dispose their instances) or waits, and its
// neighbours go on. A signal (SIGKILL, `kill-process`) hits the whole pack.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "swarm/agent/agent_shell.hpp"

namespace swarm::agent {

struct PackOptions {
  std::vector<msg::AgentId> ids;  // the pack's agents (swarm-agent --ids)
  std::uint32_t incarnation = 0;
  std::string run_dir = ".";
  double world_timeout_s = 10.0;
  std::map<msg::AgentId, groups::ScriptedRequest> scripted;  // --request-help ID:STEP:NMIN
  std::string log_level = "info";
};

// Runs the pack until every agent has ended; returns the process's exit code: the first agent's
// failure (runtime::ExitCode), else 0. `log` is the pack's own log (pack-FIRST.log).
int run_pack(const scenario::Scenario& sc, const PackOptions& o, const std::shared_ptr<spdlog::logger>& log);

}  // namespace swarm::agent
