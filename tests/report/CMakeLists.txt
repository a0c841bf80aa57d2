swarm_add_test(report_test SOURCES report_test.cpp LIBS swarm_report swarm_recorder PkgConfig::CAIRO nlohmann_json::nlohmann_json SQLite::SQLite3)
