swarm_add_test(tracking_tests
  SOURCES tracking_test.cpp team_test.cpp episode_test.cpp
  LIBS swarm_tracking swarm_scenario swarm_sim swarm_report swarm_thesis)
