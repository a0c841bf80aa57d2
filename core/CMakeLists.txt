# swarm_core: the mathematics of the thesis (Ch. III-IV and the strategies' math), pure:
# no DDS, no logging, no clock. Inputs in, results out, deterministic for a seed.
# Installed and exported as swarm::core (cmake/SwarmInstall.cmake).
add_library(swarm_core STATIC
  src/cooperative_filter.cpp src/erf.cpp src/explorability.cpp src/feasibility.cpp src/formation.cpp
  src/information_dynamics.cpp src/nmin.cpp src/noise_variance.cpp)
add_library(swarm::core ALIAS swarm_core)
target_include_directories(swarm_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(swarm_core PUBLIC Eigen3::Eigen)
