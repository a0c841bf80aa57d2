# swarm_add_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s] [SERIAL])
# One GoogleTest executable; every TEST becomes a CTest test (gtest_discover_tests). SERIAL: each
# of its tests runs alone (RUN_SERIAL), never beside another test.
include(GoogleTest)
function(swarm_add_test name)
  cmake_parse_arguments(T "SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  find_package(GTest REQUIRED)
  add_executable(${name} ${T_SOURCES})
  # The build's options first (cmake/SwarmBuildFlags.cmake), before GoogleTest's own.
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:swarm_warnings> $<BUILD_INTERFACE:swarm_sanitizers> ${T_LIBS}
                                        GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SWARM_SOURCE_DIR="${SWARM_SOURCE_DIR}" SWARM_BIN_DIR="${SWARM_BIN_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${T_SERIAL}
               ENVIRONMENT "CYCLONEDDS_URI=file://${SWARM_SOURCE_DIR}/deploy/cyclonedds.xml")
endfunction()
