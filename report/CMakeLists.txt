# swarm_report: pictures (cairo PNG + SVG) and a summary of a recorded run (`swarm report`, and
# `swarm run` at its end).
add_library(swarm_report STATIC src/report.cpp src/summary.cpp src/run_marks.cpp src/trajectories.cpp src/step_series.cpp src/group_timeline.cpp src/plot.cpp src/legend.cpp src/field_map.cpp src/run_data.cpp src/after_run.cpp src/mission.cpp src/tracking_run.cpp src/surface_run.cpp src/mission_record.cpp src/distribution.cpp src/curves.cpp)
target_include_directories(swarm_report PUBLIC include PRIVATE src)
target_link_libraries(swarm_report PUBLIC nlohmann_json::nlohmann_json swarm_config swarm_tracking swarm_surface swarm_field swarm_messages swarm_sim
  PRIVATE swarm_core swarm_check swarm_recorder swarm_scenario swarm_field PkgConfig::CAIRO SQLite::SQLite3)
