swarm_add_test(view_test SOURCES view_test.cpp
  LIBS swarm_view swarm_recorder swarm_field nlohmann_json::nlohmann_json)

# `swarm view` in real clients (view_clients.sh): headless Chromium (Debian's chromium) loads the
# page; Foxglove's own client (@foxglove/ws-protocol, with ws), installed from
# node/package-lock.json by `npm ci` into the build tree (the fixture test below), speaks
# foxglove.websocket.v1 and, under its newer name, foxglove.sdk.v1. The replay of thesis-6.3.2-mu1.3 (a group forms and dissolves) leaves
# its last screenshot at view-thesis-6.3.2-mu1.3.png in this build folder (docs/view.png is one).
find_program(SWARM_NODE node)
find_program(SWARM_NPM npm)
if(SWARM_NODE AND SWARM_NPM)
  set(node_dir "${CMAKE_CURRENT_BINARY_DIR}/node")
  foreach(f package.json package-lock.json check_foxglove.mjs check_refused.mjs)
    configure_file(node/${f} "${node_dir}/${f}" COPYONLY)
  endforeach()
  add_test(NAME ViewNode.InstallsFoxglovesWebSocketClient
           COMMAND "${SWARM_NPM}" ci --no-audit --no-fund --loglevel=error
           WORKING_DIRECTORY "${node_dir}")
  set_tests_properties(ViewNode.InstallsFoxglovesWebSocketClient PROPERTIES
    FIXTURES_SETUP view_node LABELS integration TIMEOUT 300)
  foreach(spec "ABowlReplayIsDrawnInChromiumAndPlayedToFoxglovesClientAsRecorded:bowl:replay"
               "AGroupReplayIsDrawnInChromiumAndPlayedToFoxglovesClientAsRecorded:thesis-6.3.2-mu1.3:replay"
               "ALiveRunIsDrawnWhileItRuns:bowl:live")
    string(REPLACE ":" ";" spec "${spec}")
    list(GET spec 0 name)
    list(GET spec 1 scenario)
    list(GET spec 2 mode)
    add_test(NAME ViewClients.${name}
             COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/view_clients.sh" $<TARGET_FILE:swarm> "${node_dir}"
                     "${CMAKE_CURRENT_BINARY_DIR}/clients-${scenario}-${mode}" ${scenario} ${mode}
                     "${CMAKE_CURRENT_BINARY_DIR}/view-${scenario}.png")
    set_tests_properties(ViewClients.${name} PROPERTIES
      FIXTURES_REQUIRED view_node LABELS integration TIMEOUT 180
      ENVIRONMENT "CYCLONEDDS_URI=file://${SWARM_SOURCE_DIR}/deploy/cyclonedds.xml")
  endforeach()
else()
  message(WARNING "node/npm not found: the view's tests in Chromium and Foxglove's client are not built")
endif()
