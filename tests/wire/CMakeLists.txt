swarm_add_test(wire_tests SOURCES ingress_test.cpp LIBS swarm_wire)
