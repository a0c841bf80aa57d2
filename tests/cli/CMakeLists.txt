# The `swarm` command's own behaviour: flags, messages, exit codes, validate, --dry-run (and the
# run's early refusals in both), runs, completion, the launcher's progress and summary texts, and
# sweep --out's files. Fast: nothing here starts a swarm.
swarm_add_test(cli_tests
  SOURCES cli_test.cpp progress_text_test.cpp sweep_out_test.cpp refusals_test.cpp
  LIBS swarm_launcher swarm_scenario swarm_sweep nlohmann_json::nlohmann_json)
# The README's programs are checked to exist in the full build.
add_dependencies(cli_tests swarm swarm-coordinator swarm-recorder-bench)
