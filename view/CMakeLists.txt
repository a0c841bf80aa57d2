# swarm_view: what `swarm view` shows of a run (docs/VIEW.md). Pure: the frames of a run, the
# page's JSON, the Foxglove WebSocket protocol's messages and channels, the page itself; the run
# source reads run.db (SQLite, read-only). swarm_view_server: the HTTP and WebSocket shell over
# Boost.Beast / Boost.Asio (header-only, Debian's libboost-dev).
find_package(Boost 1.74 REQUIRED)
add_library(swarm_view STATIC src/model.cpp src/foxglove.cpp src/page.cpp src/run_source.cpp)
target_include_directories(swarm_view PUBLIC include)
target_link_libraries(swarm_view PUBLIC nlohmann_json::nlohmann_json swarm_core
  PRIVATE swarm_field swarm_scenario swarm_recorder SQLite::SQLite3)

add_library(swarm_view_server STATIC src/server.cpp)
target_include_directories(swarm_view_server PUBLIC include)
target_link_libraries(swarm_view_server PUBLIC swarm_view PRIVATE Boost::boost Threads::Threads)
