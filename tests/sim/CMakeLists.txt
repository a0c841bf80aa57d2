swarm_add_test(sim_tests SOURCES simulation_test.cpp strategies_test.cpp LIBS swarm_sim)
