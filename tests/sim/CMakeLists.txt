swarm_add_test(sim_tests SOURCES simulation_test.cpp strategies_test.cpp tracking_test.cpp surface_test.cpp order_test.cpp many_groups_test.cpp LIBS swarm_sim swarm_scenario swarm_tracking swarm_surface swarm_thesis nlohmann_json::nlohmann_json)
# Sec. 7.4 on the product path over 20 seeds (a few seconds; SWARM_SURFACE_SEEDS=N for more).
swarm_add_test(sim_surface_seeds_tests
  SOURCES surface_seeds_test.cpp
  LIBS swarm_sim swarm_scenario swarm_surface swarm_thesis)
# The thesis's Sec. 6.3 figures over seeds 1-50 on the in-process sweep library.
swarm_add_test(sim_thesis_figures_tests
  SOURCES thesis_figures_test.cpp
  LIBS swarm_sweep swarm_scenario swarm_thesis)
