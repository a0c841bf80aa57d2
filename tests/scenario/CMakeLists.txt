swarm_add_test(scenario_tests
  SOURCES scenario_test.cpp bad_files_test.cpp demo_budget_test.cpp strategy_spec_test.cpp config_names_test.cpp
  LIBS swarm_scenario)
