swarm_add_test(check_test SOURCES check_test.cpp LIBS swarm_check swarm_recorder SQLite::SQLite3)
