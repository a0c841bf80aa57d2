# Group-formation protocol (swarm_groups): scenario tests and seeded schedules on the simulated
# network (label unit), and a longer run of schedules (label soak; SWARM_SOAK_SCHEDULES=N).
# Replay one schedule: SWARM_GROUPS_SEED=<seed> ctest -R GroupSchedules --output-on-failure
swarm_add_test(coordinator_tests
  SOURCES group_formation_test.cpp group_membership_test.cpp group_schedules_test.cpp lockstep_time_test.cpp presence_test.cpp
  LIBS swarm_groups)
swarm_add_test(coordinator_soak_tests
  SOURCES group_soak_test.cpp
  LIBS swarm_groups
  LABELS soak
  TIMEOUT 3600)
