swarm_add_test(field_tests
  SOURCES field_test.cpp noise_test.cpp latency_test.cpp world_test.cpp target_test.cpp
  LIBS swarm_field)
