# Micro-benchmarks of the pure core.
add_executable(bench_core bench_filters.cpp)
target_link_libraries(bench_core PRIVATE swarm_core benchmark::benchmark)
