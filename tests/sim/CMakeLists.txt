swarm_add_test(sim_tests SOURCES simulation_test.cpp strategies_test.cpp tracking_test.cpp surface_test.cpp order_test.cpp LIBS swarm_sim swarm_tracking swarm_surface nlohmann_json::nlohmann_json)
