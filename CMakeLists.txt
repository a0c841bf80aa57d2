cmake_minimum_required(VERSION 3.22)
project(swarm VERSION 0.1.0 DESCRIPTION "Cooperative exploration of noisy scalar fields over Cyclone DDS" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SWARM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SWARM_BUILD_TESTS "Build the tests" ON)
option(SWARM_BUILD_BENCH "Build the benchmarks" ON)
option(SWARM_FUZZ "Build only the libFuzzer targets (clang; the fuzz preset, fuzz/CMakeLists.txt)" OFF)

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(tinyxml2 REQUIRED)  # isolation/: the generated Cyclone DDS configs, read and written as XML
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)

# Where the shipped DDS configuration and scenarios live, for the source tree and for installs.
set(SWARM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(SWARM_BIN_DIR "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${SWARM_BIN_DIR}")

include(GNUInstallDirs)
include(cmake/SwarmTesting.cmake)
include(cmake/SwarmBuildFlags.cmake)  # swarm_warnings, swarm_sanitizers: linked into every target at the end

if(SWARM_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)  # the fuzzers and the libraries they test, nothing else
  swarm_link_build_flags("${CMAKE_CURRENT_SOURCE_DIR}")
  return()
endif()

# Libraries, one concept each (docs/ARCHITECTURE.md, "Layout").
add_subdirectory(idl)            # swarm_idl: generated DDS types
add_subdirectory(core)           # swarm_core: the pure mathematics
add_subdirectory(spawn)          # swarm_spawn: fork/exec of child processes (launcher, isolation)
add_subdirectory(messages)       # swarm_messages: C++ message types shared by logic and transports
add_subdirectory(wire)           # swarm_wire: ingress checks of every topic (pure)
add_subdirectory(faults)         # swarm_faults: fault plans, schedule, transport rules (pure)
add_subdirectory(field_service)  # swarm_field (pure world model) + swarm-field-service
add_subdirectory(config)         # swarm_config: a scenario's typed configuration (header-only)
add_subdirectory(scenario)       # swarm_scenario: YAML scenarios -> swarm_config (the parser)
add_subdirectory(mission)        # swarm_mission: the referee (stop condition, distances to sources)
add_subdirectory(coordinator)    # swarm_groups (pure protocol) + swarm-coordinator
add_subdirectory(strategies)     # swarm_strategies: switching, cooperative group step, fish-school seeking
add_subdirectory(tracking)       # swarm_tracking: bearings-only target tracking (Sec. 6.4)
add_subdirectory(surface)        # swarm_surface: 3D level-surface curve tracking (Ch. VII)
add_subdirectory(agent)          # swarm_agent (pure logic) + swarm-agent
add_subdirectory(driver)         # swarm_driver: the agent's and the world's step drivers (pure)
add_subdirectory(dds)            # swarm_dds: RAII over the Cyclone C API, message conversion
add_subdirectory(security)       # swarm_security: secure mode's run CA, identities, signed governance and permissions
add_subdirectory(runtime)        # swarm_runtime: process shells' common parts (logging, config, signals)
add_subdirectory(sim)            # swarm_sim: the in-memory bus and lock-step driver
add_subdirectory(isolation)      # swarm_isolation: network namespaces per process, nft faults, compose files
add_subdirectory(launcher)       # swarm_launcher: starts and supervises a run
add_subdirectory(analyze)        # swarm_analyze: `swarm analyze` (explorability, N_min, filters)
add_subdirectory(recorder)       # swarm_recorder (run database) + swarm-recorder
add_subdirectory(report)         # swarm_report: pictures and summary from a run database
add_subdirectory(check)          # swarm_check: invariants over a run database
add_subdirectory(export)         # swarm_export: a run database to MCAP and CSV
add_subdirectory(sweep)          # swarm_sweep: one episode of a sweep, in process or as a real run
add_subdirectory(thesis)         # swarm_thesis: the thesis's reference results and tolerances (data)
add_subdirectory(reproduce)      # swarm_reproduce: every thesis experiment against its reference
add_subdirectory(view)           # swarm_view, swarm_view_server: `swarm view`, the page and Foxglove WebSocket
add_subdirectory(bench)          # swarm_bench (`swarm bench`), swarm-bench-raw; bench_core if SWARM_BUILD_BENCH
add_subdirectory(cli)            # swarm: the user's command

include(cmake/SwarmInstall.cmake)  # cmake --install: programs, share/swarm, swarm::core for find_package

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

swarm_link_build_flags("${CMAKE_CURRENT_SOURCE_DIR}")  # every target defined above (cmake/SwarmBuildFlags.cmake)
