swarm_add_test(dds_tests SOURCES roundtrip_test.cpp config_test.cpp discovery_test.cpp listener_test.cpp shared_reader_test.cpp LIBS swarm_dds swarm_runtime)
