# swarm_strategies: the pure exploration strategies of the thesis (Ch. V-VI): individual
# gradient seeking (eq. (49)-(52)), the Razumikhin switch (Alg. 6.1.4) and the SNR back-switch
# (Alg. 6.2.1), the cooperative group step (eq. (53) with the Ch. IV filters and the Jacobi
# formation), and fish-school gradient-free seeking (eq. (54)-(90)). No DDS, no logging, no clock: inputs in, outputs out.
add_library(swarm_strategies STATIC
  src/gradient.cpp
  src/switching.cpp
  src/group_estimator.cpp
  src/fish.cpp
  src/self_organize.cpp)
target_include_directories(swarm_strategies PUBLIC include)
target_link_libraries(swarm_strategies PUBLIC swarm_core swarm_messages)
