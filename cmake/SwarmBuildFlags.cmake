# The compile and link options of swarm's own targets, target-scoped (no add_compile_options): two
# INTERFACE targets that swarm_link_build_flags() links PRIVATE into every library and program the
# build defines (tests, benchmarks and fuzzers included). They are linked as $<BUILD_INTERFACE:...>,
# so the exported swarm:: targets (cmake/SwarmInstall.cmake) carry none of them to a user's project.
#   swarm_warnings    -Wall -Wextra -Wpedantic (C++: no deprecation warnings)
#   swarm_sanitizers  with SWARM_SANITIZE: ASan and UBSan; the fuzz build (fuzz/CMakeLists.txt)
#                     adds libFuzzer's coverage instrumentation to it
add_library(swarm_warnings INTERFACE)
target_compile_options(swarm_warnings INTERFACE -Wall -Wextra -Wpedantic
                                                $<$<COMPILE_LANGUAGE:CXX>:-Wno-deprecated-declarations>)
add_library(swarm_sanitizers INTERFACE)
if(SWARM_SANITIZE)
  target_compile_options(swarm_sanitizers INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
  target_link_options(swarm_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# swarm_link_build_flags(DIR): links both into every compiled target defined in DIR and in the
# directories below it. The root CMakeLists.txt calls it once, after every target exists, so a new
# library or program gets the options without a line of its own (and cannot be forgotten).
function(swarm_link_build_flags dir)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      target_link_libraries(${t} PRIVATE $<BUILD_INTERFACE:swarm_warnings> $<BUILD_INTERFACE:swarm_sanitizers>)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    swarm_link_build_flags("${sub}")
  endforeach()
endfunction()
