# swarm_bench: `swarm bench` as a library (cli/cmd_bench.cpp is its shell): swarm's figures beside
# raw Cyclone DDS, measured in the same run (README "Performance").
add_library(swarm_bench STATIC
  src/bench.cpp
  src/harness.cpp
  src/raw_patterns.cpp
  src/roundtrip.cpp
  src/lockstep.cpp
  src/secure.cpp
  src/wallclock.cpp
  src/formation.cpp
  src/probes.cpp
  src/ddsperf.cpp
  src/idle.cpp
  src/sweep_bench.cpp
  src/scaling.cpp
  src/scaling_table.cpp)
target_include_directories(swarm_bench PUBLIC include)
target_link_libraries(swarm_bench
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE swarm_core swarm_launcher swarm_runtime swarm_dds swarm_security swarm_report swarm_scenario
          swarm_sweep)

# swarm-bench-raw: the raw DDS baseline (C API and the generated types only).
add_executable(swarm-bench-raw raw_dds.cpp)
target_link_libraries(swarm-bench-raw PRIVATE swarm_idl swarm_core)

# Micro-benchmarks of the pure core.
if(SWARM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_core bench_filters.cpp)
  target_link_libraries(bench_core PRIVATE swarm_core benchmark::benchmark)
endif()

# CI runs `swarm bench --quick --json` to check that it works and that every key is there
# (no timing assertions). enable_testing() here because bench/ is added before tests/.
if(SWARM_BUILD_TESTS)
  enable_testing()
  swarm_add_test(bench_tests
    SOURCES tests/bench_quick_test.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS integration
    TIMEOUT 180)
  add_dependencies(bench_tests swarm swarm-bench-raw swarm-agent swarm-field-service swarm-recorder)
  # `swarm bench --scaling --quick --json`: the curve's rows, its CSV and its picture (about 30 s).
  swarm_add_test(bench_scaling_tests
    SOURCES tests/bench_scaling_test.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS integration
    TIMEOUT 180)
  add_dependencies(bench_scaling_tests swarm swarm-bench-raw swarm-agent swarm-field-service swarm-recorder)
  swarm_add_test(bench_unit_tests SOURCES tests/ddsperf_test.cpp tests/scaling_table_test.cpp
    LIBS swarm_bench nlohmann_json::nlohmann_json)
endif()
