# spawn: fork/exec of the launcher's children and the isolation code's commands (unit, no root).
swarm_add_test(spawn_tests SOURCES spawn_test.cpp LIBS swarm_spawn)
