# Another vendor's DDS against a real run: Fast DDS 2.9 programs built from idl/swarm.idl by
# eProsima's fastddsgen (at build time, so the IDL's portability is tested on every build) and the
# shipped profile deploy/fastdds.xml. Built only when Fast DDS and fastddsgen are installed
# (deploy/install-deps.sh installs both).
find_package(fastrtps 2.9 QUIET)
find_package(fastcdr QUIET)
find_program(SWARM_FASTDDSGEN fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT SWARM_FASTDDSGEN)
  message(STATUS "tests/interop: Fast DDS (libfastrtps-dev) or fastddsgen not found; the interop tests are not built")
  return()
endif()

set(_gen "${CMAKE_CURRENT_BINARY_DIR}/fastdds_gen")
set(_gen_files "${_gen}/swarm.cxx" "${_gen}/swarm.h" "${_gen}/swarmPubSubTypes.cxx" "${_gen}/swarmPubSubTypes.h")
add_custom_command(
  OUTPUT ${_gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_gen}"
  COMMAND ${SWARM_FASTDDSGEN} -replace -d "${_gen}" "${SWARM_SOURCE_DIR}/idl/swarm.idl"
  DEPENDS "${SWARM_SOURCE_DIR}/idl/swarm.idl"
  COMMENT "fastddsgen idl/swarm.idl"
  VERBATIM)
add_library(swarm_fastdds_types STATIC "${_gen}/swarm.cxx" "${_gen}/swarmPubSubTypes.cxx")
target_include_directories(swarm_fastdds_types PUBLIC "${_gen}")
target_link_libraries(swarm_fastdds_types PUBLIC fastrtps fastcdr)
target_compile_options(swarm_fastdds_types PRIVATE -w)  # generated code

set(SWARM_INTEROP_BIN_DIR "${CMAKE_BINARY_DIR}/tests")
foreach(prog reader writer agent)
  add_executable(swarm-fastdds-${prog} fastdds_${prog}.cpp)
  target_link_libraries(swarm-fastdds-${prog} PRIVATE swarm_fastdds_types nlohmann_json::nlohmann_json SQLite::SQLite3
                        Threads::Threads)
  set_target_properties(swarm-fastdds-${prog} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${SWARM_INTEROP_BIN_DIR}")
endforeach()

# Label interop: run on its own (deploy/test.sh runs it last, one test at a time). The world waits
# for outside readers to match (--observers), not to keep up, so a Fast DDS reader that another
# test's processes starve of the CPU can fall behind a topic's KEEP_LAST depth and lose samples.
swarm_add_test(interop_tests
  SOURCES fastdds_interop_test.cpp idl_bounds_test.cpp
  LIBS swarm_dds swarm_idl swarm_runtime swarm_recorder nlohmann_json::nlohmann_json
  LABELS interop
  TIMEOUT 180)
target_compile_definitions(interop_tests PRIVATE SWARM_INTEROP_BIN_DIR="${SWARM_INTEROP_BIN_DIR}")
add_dependencies(interop_tests swarm-fastdds-reader swarm-fastdds-writer swarm-fastdds-agent swarm swarm-agent swarm-field-service
                 swarm-coordinator swarm-recorder)
