swarm_add_test(faults_tests
  SOURCES fault_test.cpp schedule_test.cpp transport_test.cpp
  LIBS swarm_faults)
