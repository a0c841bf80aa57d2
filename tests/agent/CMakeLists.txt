swarm_add_test(agent_tests SOURCES gradient_test.cpp agent_logic_test.cpp from_scenario_test.cpp step_window_test.cpp LIBS swarm_agent)
