swarm_add_test(strategies_tests
  SOURCES gradient_test.cpp switching_test.cpp group_fish_test.cpp self_organize_test.cpp
  LIBS swarm_strategies swarm_field)
