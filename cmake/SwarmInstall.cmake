# `cmake --install BUILD [--prefix P]`: what a user or a package gets (docs/ARCHITECTURE.md, "Installing").
#   P/bin/                 swarm and the programs it starts (each finds the others beside itself)
#   P/share/swarm/         scenarios/, deploy/ (the loopback DDS configs, container recipe) and the
#                          tools `swarm bench` runs; runtime::share_path finds them there
#   P/include/swarm/       the headers of the exported libraries
#   P/lib/cmake/swarm/     swarmConfig.cmake: find_package(swarm) gives swarm::core (the thesis's
#                          mathematics) and swarm::messages (the C++ form of every topic)
# The other libraries are the programs' insides (they carry DDS, SQLite and generated types) and
# are not installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS swarm swarm-agent swarm-field-service swarm-coordinator swarm-recorder swarm-bench-raw
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(_swarm_share "${CMAKE_INSTALL_DATADIR}/swarm")
install(DIRECTORY "${SWARM_SOURCE_DIR}/scenarios/" DESTINATION "${_swarm_share}/scenarios")
install(FILES "${SWARM_SOURCE_DIR}/deploy/cyclonedds.xml" "${SWARM_SOURCE_DIR}/deploy/fastdds.xml"
              "${SWARM_SOURCE_DIR}/deploy/Dockerfile" "${SWARM_SOURCE_DIR}/deploy/Dockerfile.dockerignore"
        DESTINATION "${_swarm_share}/deploy")
install(DIRECTORY "${SWARM_SOURCE_DIR}/deploy/podman/" DESTINATION "${_swarm_share}/deploy/podman" USE_SOURCE_PERMISSIONS)
install(FILES "${SWARM_SOURCE_DIR}/coordinator/tools/formation_bench.py" DESTINATION "${_swarm_share}/coordinator/tools")

set_target_properties(swarm_core PROPERTIES EXPORT_NAME core)
set_target_properties(swarm_messages PROPERTIES EXPORT_NAME messages)
install(TARGETS swarm_core swarm_messages EXPORT swarmTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${SWARM_SOURCE_DIR}/core/include/" "${SWARM_SOURCE_DIR}/messages/include/"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_swarm_cmake "${CMAKE_INSTALL_LIBDIR}/cmake/swarm")
install(EXPORT swarmTargets NAMESPACE swarm:: FILE swarmTargets.cmake DESTINATION "${_swarm_cmake}")
configure_package_config_file("${SWARM_SOURCE_DIR}/cmake/swarmConfig.cmake.in" "${CMAKE_BINARY_DIR}/swarmConfig.cmake"
                              INSTALL_DESTINATION "${_swarm_cmake}")
write_basic_package_version_file("${CMAKE_BINARY_DIR}/swarmConfigVersion.cmake" VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/swarmConfig.cmake" "${CMAKE_BINARY_DIR}/swarmConfigVersion.cmake"
        DESTINATION "${_swarm_cmake}")
