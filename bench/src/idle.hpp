#pragma once
// (i) of `swarm bench`: the CPU a wall-clock agent uses while the world waits for the rest of the
// swarm. Its timer starts at the world's first step; before it did, an agent whose tick was
// overdue waited with a timeout of zero, one core spinning per agent (0.3 CPU-s in 2 s, against
// 0.01 now), which slowed a large start-up by minutes.
#include <nlohmann/json.hpp>

#include <string>

namespace swarm::bench {

// Starts a field service that waits for 2 agents (`scenario`: a wall-clock one of 2 agents) and
// only agent 0, from the programs in `bin`, in a DDS domain of its own with `dds_uri`; once agent
// 0 is up and has heard the waiting world, measures its CPU (user + system, /proc/PID/stat) over
// `seconds`. Logs go to `dir`. {"cpu_s", "wall_s", "cpu_per_s"}, or {"error": ...}.
nlohmann::json waiting_agent_cpu(const std::string& bin, const std::string& dir, const std::string& scenario,
                                 const std::string& dds_uri, double seconds);

}  // namespace swarm::bench
