# swarm_tracking: bearings-only target tracking of thesis Sec. 6.4, pure (no DDS, no logging,
# no clock): bearings eq. (103)-(105), the EKF eq. (106)-(110), the Fisher-information-optimal
# formation eq. (111)-(116), group motion eq. (117)-(119), the Alg. 6.4.1 merge condition, and an
# in-process episode runner over a Scenario (deterministic for a seed).
add_library(swarm_tracking STATIC src/bearing.cpp src/formation.cpp src/merge.cpp src/team.cpp src/episode.cpp)
target_include_directories(swarm_tracking PUBLIC include)
target_link_libraries(swarm_tracking PUBLIC swarm_core swarm_config swarm_field)
