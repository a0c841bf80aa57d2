swarm_add_test(export_test SOURCES mcap_writer_test.cpp run_export_test.cpp
  LIBS swarm_export swarm_recorder nlohmann_json::nlohmann_json)

# The files of a real run in real readers: the official MCAP reader (@mcap/core) and csv-parse,
# installed from node/package-lock.json by `npm ci` into the build tree (the fixture test below).
find_program(SWARM_NODE node)
find_program(SWARM_NPM npm)
if(SWARM_NODE AND SWARM_NPM)
  set(node_dir "${CMAKE_CURRENT_BINARY_DIR}/node")
  foreach(f package.json package-lock.json check_export.mjs)
    configure_file(node/${f} "${node_dir}/${f}" COPYONLY)
  endforeach()
  add_test(NAME ExportNode.InstallsTheOfficialMcapReader
           COMMAND "${SWARM_NPM}" ci --no-audit --no-fund --loglevel=error
           WORKING_DIRECTORY "${node_dir}")
  set_tests_properties(ExportNode.InstallsTheOfficialMcapReader PROPERTIES
    FIXTURES_SETUP export_node LABELS integration TIMEOUT 300)
  # bowl: poses, readings, measurements, clock, events; thesis-6.3.2-mu1.3 adds a group (group
  # messages, states, estimates with their JSON arrays) and switches.
  foreach(pair "ABowlRunExportedToMcapAndCsvReadsBackWholeInTheOfficialReader:bowl"
               "AGroupRunExportedToMcapAndCsvReadsBackWholeInTheOfficialReader:thesis-6.3.2-mu1.3")
    string(REPLACE ":" ";" pair "${pair}")
    list(GET pair 0 name)
    list(GET pair 1 scenario)
    add_test(NAME ExportRoundTrip.${name}
             COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/export_roundtrip.sh" $<TARGET_FILE:swarm> "${node_dir}"
                     "${CMAKE_CURRENT_BINARY_DIR}/roundtrip-${scenario}" ${scenario})
    set_tests_properties(ExportRoundTrip.${name} PROPERTIES
      FIXTURES_REQUIRED export_node LABELS integration TIMEOUT 180
      ENVIRONMENT "CYCLONEDDS_URI=file://${SWARM_SOURCE_DIR}/deploy/cyclonedds.xml")
  endforeach()
else()
  message(WARNING "node/npm not found: the MCAP round-trip test through @mcap/core is not built")
endif()
