# `cmake --install` into an empty prefix: the installed swarm runs a scenario with its own shipped
# files, and a project of a user's own builds against it with find_package(swarm).
add_test(NAME install_puts_a_runnable_swarm_and_a_find_package_config_in_a_prefix
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_BINARY_DIR}" "${SWARM_SOURCE_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/install-test")
set_tests_properties(install_puts_a_runnable_swarm_and_a_find_package_config_in_a_prefix PROPERTIES LABELS integration
                     TIMEOUT 300)
