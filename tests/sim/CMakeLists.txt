swarm_add_test(sim_tests SOURCES simulation_test.cpp strategies_test.cpp tracking_test.cpp surface_test.cpp LIBS swarm_sim swarm_tracking swarm_surface nlohmann_json::nlohmann_json)
# Sec. 7.4 on the product path over many seeds (minutes: label soak; SWARM_SURFACE_SEEDS=N,
# SWARM_SURFACE_EPISODE=1 adds the separate episode's figures for comparison).
swarm_add_test(sim_surface_soak_tests
  SOURCES surface_soak_test.cpp
  LIBS swarm_sim swarm_surface
  LABELS soak
  TIMEOUT 1800)
