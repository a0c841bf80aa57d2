# swarm_core: the mathematics of the thesis (Ch. III-IV and the strategies' math), pure:
# no DDS, no logging, no clock. Inputs in, results out, deterministic for a seed.
file(GLOB SWARM_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
if(SWARM_CORE_SOURCES)
  add_library(swarm_core STATIC ${SWARM_CORE_SOURCES})
  target_include_directories(swarm_core PUBLIC include)
  target_link_libraries(swarm_core PUBLIC Eigen3::Eigen)
else()
  add_library(swarm_core INTERFACE)
  target_include_directories(swarm_core INTERFACE include)
  target_link_libraries(swarm_core INTERFACE Eigen3::Eigen)
endif()
