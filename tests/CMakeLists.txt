# Tests, one folder per subject (unit tests beside nothing but their subject), plus integration
# tests that start real processes over DDS on loopback. Labels: unit, integration, soak, fault.
foreach(dir core spawn wire field scenario strategies tracking surface coordinator agent driver dds security sim launcher isolation recorder report check export view faults cli reproduce integration reliability interop ros2 hostile containers install)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
