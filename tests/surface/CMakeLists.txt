swarm_add_test(surface_tests
  SOURCES surface_test.cpp team_test.cpp episode_test.cpp
  LIBS swarm_surface swarm_field swarm_scenario swarm_sim swarm_report)
