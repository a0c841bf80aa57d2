# swarm: the user's command (subcommands in cmd_*.cpp). Links libraries only.
add_executable(swarm main.cpp cmd_run.cpp cmd_analyze.cpp cmd_report.cpp cmd_check.cpp
  cmd_sweep.cpp cmd_bench.cpp cmd_fault.cpp cmd_clean.cpp cmd_compose.cpp cmd_export.cpp cmd_validate.cpp cmd_runs.cpp cmd_completion.cpp cmd_reproduce.cpp cmd_view.cpp flags.cpp guard.cpp)
target_link_libraries(swarm PRIVATE swarm_sweep swarm_thesis swarm_reproduce swarm_sim swarm_tracking swarm_surface swarm_agent swarm_bench swarm_launcher swarm_isolation swarm_dds swarm_analyze swarm_report swarm_check swarm_export swarm_view_server swarm_recorder swarm_runtime swarm_scenario CLI11::CLI11)
target_compile_definitions(swarm PRIVATE SWARM_VERSION="${PROJECT_VERSION}")
# The launcher starts these from the directory of `swarm`.
add_dependencies(swarm swarm-agent swarm-field-service swarm-recorder swarm-bench-raw)
