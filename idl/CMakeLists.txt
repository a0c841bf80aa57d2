# swarm_idl: the C types and descriptors that Cyclone's idlc generates from swarm.idl, compiled
# once into a static library. (idlc_generate makes an INTERFACE target whose .c files would be
# compiled again by every target that links it, so we take its sources and compile them here.)
idlc_generate(TARGET swarm_idl_gen FILES swarm.idl WARNINGS no-implicit-extensibility)
get_target_property(_swarm_idl_sources swarm_idl_gen INTERFACE_SOURCES)
add_library(swarm_idl STATIC ${_swarm_idl_sources})
add_dependencies(swarm_idl swarm_idl_gen_generate)
target_include_directories(swarm_idl PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(swarm_idl PUBLIC CycloneDDS::ddsc)
set_target_properties(swarm_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(swarm_idl PRIVATE -Wno-pedantic)
