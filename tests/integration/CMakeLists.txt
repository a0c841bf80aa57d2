# Real processes over real DDS on loopback. Each test kills what it starts and checks that
# nothing of its run is left running.
swarm_add_test(integration_tests
  SOURCES swarm_run_test.cpp groups_test.cpp strategies_test.cpp swarm_sweep_test.cpp lost_data_test.cpp
  LIBS swarm_dds swarm_runtime swarm_field swarm_scenario swarm_sim swarm_recorder nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)
add_dependencies(integration_tests swarm swarm-agent swarm-field-service swarm-coordinator swarm-recorder)

# Pack mode (swarm run --agents-per-process K): packed runs against unpacked ones, faults on one
# agent of a pack.
swarm_add_test(pack_tests
  SOURCES pack_test.cpp
  LIBS swarm_recorder nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600)
add_dependencies(pack_tests swarm swarm-agent swarm-field-service swarm-recorder)

# One path (docs/ARCHITECTURE.md): every shipped lock-step scenario, over DDS and in process,
# episode by episode; ten runs of one seed beside a CPU hog (its own, controlled load); a group
# member SIGSTOPped for three leases inside a step. Long: the soak label. SERIAL: beside another
# test of the label, a 2-core machine can starve a process of these runs for longer than half of
# clock.step_timeout_s, and a forced step can part the run from the in-process one (the group
# protocol's lease no longer can: it counts in the world's steps, docs/GROUP_FORMATION.md, "Time").
swarm_add_test(one_path_tests
  SOURCES one_path_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS soak
  TIMEOUT 1800
  SERIAL)
add_dependencies(one_path_tests swarm swarm-agent swarm-field-service swarm-recorder)
