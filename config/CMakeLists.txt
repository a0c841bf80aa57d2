# swarm_config: a scenario's configuration as plain types, every kind an enum (header-only; no YAML:
# swarm_scenario reads the files). What the libraries that run a scenario depend on.
add_library(swarm_config INTERFACE)
target_include_directories(swarm_config INTERFACE include)
target_link_libraries(swarm_config INTERFACE swarm_core swarm_field swarm_faults)
