# Hostile peers (issue 17): swarm-rogue joins a run's DDS domain with the C types of idl/swarm.idl
# and publishes forged samples; the suite runs each attack against a real `swarm run` and compares
# the run with an unattacked run of the same seed. Label fault: .ci/run's fault stage.
idlc_generate(TARGET swarm_rogue_idl FILES rogue_unbounded.idl WARNINGS no-implicit-extensibility)
add_executable(swarm-rogue rogue.cpp)
target_link_libraries(swarm-rogue PRIVATE swarm_dds swarm_idl swarm_rogue_idl nlohmann_json::nlohmann_json)
set_target_properties(swarm-rogue PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

swarm_add_test(hostile_peer_tests
  SOURCES hostile_peer_test.cpp
  LIBS swarm_runtime swarm_recorder nlohmann_json::nlohmann_json
  LABELS fault
  TIMEOUT 240)
target_compile_definitions(hostile_peer_tests PRIVATE SWARM_ROGUE="$<TARGET_FILE:swarm-rogue>")
add_dependencies(hostile_peer_tests swarm-rogue swarm swarm-agent swarm-field-service swarm-coordinator swarm-recorder)
