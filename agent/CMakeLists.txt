# swarm_agent: the agent's decision logic, pure (driven by agent/main.cpp over DDS, or by
# swarm_sim in one process). swarm-agent: the process, one per agent.
# One class per strategy over a shared core (src/strategy/; registry.cpp lists them).
add_library(swarm_agent STATIC
  src/agent.cpp
  src/from_scenario.cpp
  src/membership.cpp
  src/strategy/core.cpp
  src/strategy/registry.cpp
  src/strategy/gradient.cpp
  src/strategy/group_seeking.cpp
  src/strategy/switching.cpp
  src/strategy/cooperative.cpp
  src/strategy/fish.cpp
  src/strategy/tracking.cpp
  src/strategy/surface.cpp)
target_include_directories(swarm_agent PUBLIC include PRIVATE src)
target_link_libraries(swarm_agent PUBLIC swarm_core swarm_messages swarm_config swarm_strategies swarm_groups swarm_tracking swarm_surface PRIVATE nlohmann_json::nlohmann_json)

# swarm_agent_shell: AgentShell, one agent over DDS (its driver, its endpoints, its group service),
# and run_pack, K of them on one participant (pack mode).
add_library(swarm_agent_shell STATIC shell/agent_shell.cpp shell/agent_startup.cpp shell/agent_pack.cpp)
target_include_directories(swarm_agent_shell PUBLIC shell/include)
target_link_libraries(swarm_agent_shell PUBLIC swarm_driver swarm_groups_dds spdlog::spdlog PRIVATE swarm_runtime nlohmann_json::nlohmann_json)

add_executable(swarm-agent main.cpp)
target_link_libraries(swarm-agent PRIVATE swarm_agent_shell swarm_runtime swarm_scenario)
