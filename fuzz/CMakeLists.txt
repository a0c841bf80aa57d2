# libFuzzer targets (the `fuzz` preset, SWARM_FUZZ=ON): this configuration builds only the
# fuzzers and the few libraries they need, with clang's -fsanitize=fuzzer,address,undefined; the
# normal (gcc) build is another configuration. Each fuzzer is a CTest test of label `fuzz` that
# runs for SWARM_FUZZ_SECONDS on its corpus; a crash, leak, UBSan error, out-of-memory or an input
# slower than SWARM_FUZZ_TIMEOUT seconds fails it. How to run them: docs/SECURITY.md, "Fuzzing".
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SWARM_FUZZ needs clang (libFuzzer): configure with the `fuzz` preset")
endif()
set(SWARM_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzzer runs as a CTest test")
set(SWARM_FUZZ_TIMEOUT 5 CACHE STRING "Seconds one input may take before it counts as a hang")

# Everything compiled here is instrumented for coverage and checked by ASan and UBSan; UBSan
# errors abort (they are failures, not warnings). swarm_sanitizers is linked into every target of
# this build (cmake/SwarmBuildFlags.cmake).
target_compile_options(swarm_sanitizers INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                  -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_link_options(swarm_sanitizers INTERFACE -fsanitize=address,undefined)

# The libraries under test and what they link. EXCLUDE_FROM_ALL: only what a fuzzer links is built
# (the process shells in these folders are not).
foreach(dir idl core messages faults field_service config scenario wire)
  add_subdirectory("${SWARM_SOURCE_DIR}/${dir}" "${CMAKE_CURRENT_BINARY_DIR}/lib/${dir}" EXCLUDE_FROM_ALL)
endforeach()

set(SWARM_FUZZ_WORK "${CMAKE_CURRENT_BINARY_DIR}/work")
# swarm_add_fuzzer(NAME SOURCES ... LIBS ... SEEDS dir... [DICT file])
# NAME_fuzzer, and the CTest test fuzz.NAME: NAME_fuzzer on work/NAME/corpus (where it adds what it
# finds) and the seed folders, crash inputs in work/NAME/ (their paths are in the test's output).
# fuzz/regressions/NAME/ holds inputs that once failed: every run replays them first.
function(swarm_add_fuzzer name)
  cmake_parse_arguments(F "" "DICT" "SOURCES;LIBS;SEEDS" ${ARGN})
  add_executable(${name}_fuzzer ${F_SOURCES})
  target_link_libraries(${name}_fuzzer PRIVATE ${F_LIBS})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  file(MAKE_DIRECTORY "${SWARM_FUZZ_WORK}/${name}/corpus")
  set(dict)
  if(F_DICT)
    set(dict "-dict=${F_DICT}")
  endif()
  add_test(NAME fuzz.${name}
           COMMAND ${name}_fuzzer -max_total_time=${SWARM_FUZZ_SECONDS} -timeout=${SWARM_FUZZ_TIMEOUT}
                   -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 ${dict}
                   "-artifact_prefix=${SWARM_FUZZ_WORK}/${name}/"
                   "${SWARM_FUZZ_WORK}/${name}/corpus" ${F_SEEDS})
  math(EXPR limit "${SWARM_FUZZ_SECONDS} * 2 + 60")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${limit}
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

# ---- scenario loader ---------------------------------------------------------------------------
# Seeds: the bad-file table (written at build time by write_scenario_seeds) and the shipped
# scenarios. Dictionary: every key and choice the loader knows, taken from its sources and the
# enums' names (swarm_config).
add_executable(write_scenario_seeds write_scenario_seeds.cpp)
target_include_directories(write_scenario_seeds PRIVATE "${SWARM_SOURCE_DIR}/tests/scenario")
set(scenario_seeds "${SWARM_FUZZ_WORK}/scenario/seeds")
add_custom_command(OUTPUT "${scenario_seeds}/.written"
                   COMMAND write_scenario_seeds "${scenario_seeds}"
                   COMMAND ${CMAKE_COMMAND} -E touch "${scenario_seeds}/.written"
                   DEPENDS write_scenario_seeds "${SWARM_SOURCE_DIR}/tests/scenario/bad_files.hpp"
                   COMMENT "Writing the scenario fuzzer's seeds (the bad-file table)")
add_custom_target(scenario_seeds ALL DEPENDS "${scenario_seeds}/.written")

# The sources are the loader's libraries' own lists (their CMakeLists name every file, no glob); a
# change to one of them configures again, so the dictionary follows the keys.
set(dict_sources)
foreach(lib swarm_scenario swarm_faults swarm_field)
  get_target_property(lib_dir ${lib} SOURCE_DIR)
  get_target_property(lib_sources ${lib} SOURCES)
  foreach(src IN LISTS lib_sources)
    if(src MATCHES "\\.cpp$")
      cmake_path(ABSOLUTE_PATH src BASE_DIRECTORY "${lib_dir}")
      list(APPEND dict_sources "${src}")
    endif()
  endforeach()
endforeach()
# The enum words of the typed configuration (swarm_config is header-only: its headers, by name).
foreach(hdr names.hpp scenario.hpp)
  list(APPEND dict_sources "${SWARM_SOURCE_DIR}/config/include/swarm/config/${hdr}")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dict_sources})
set(words)
foreach(src IN LISTS dict_sources)
  file(READ "${src}" text)
  string(REGEX MATCHALL "\"[a-z_][a-z0-9_]+\"" found "${text}")
  list(APPEND words ${found})
endforeach()
list(REMOVE_DUPLICATES words)
list(SORT words)
list(JOIN words "\n" words)
file(WRITE "${SWARM_FUZZ_WORK}/scenario/yaml.dict"
     "# The scenario loader's keys and choices (from its sources), and YAML's punctuation.\n${words}\n"
     "\": \"\n\"- \"\n\"[\"\n\"]\"\n\"{\"\n\"}\"\n\", \"\n\"---\"\n\"&a \"\n\"*a\"\n\"!!str \"\n\"1e308\"\n\"-1\"\n\".nan\"\n\".inf\"\n"
     "\"18446744073709551615\"\n\"#--set \"\n")

swarm_add_fuzzer(scenario SOURCES scenario_fuzzer.cpp LIBS swarm_scenario swarm_field
                 SEEDS "${scenario_seeds}" "${SWARM_SOURCE_DIR}/scenarios" "${CMAKE_CURRENT_SOURCE_DIR}/regressions/scenario"
                 DICT "${SWARM_FUZZ_WORK}/scenario/yaml.dict")

# ---- the ingress checks (swarm_wire), on serialized samples --------------------------------------
# swarm_fuzz_codec: CDR bytes <-> messages through Cyclone's deserialiser and swarm_dds's own
# conversions (wire_codec.cpp compiles dds/src/topics.cpp). Seeds: every topic's samples as a run
# writes them and the hostile peer's attacks (docs/SECURITY.md), written at build time by write_wire_seeds.
add_library(swarm_fuzz_codec STATIC wire_codec.cpp)
target_include_directories(swarm_fuzz_codec PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" PRIVATE "${SWARM_SOURCE_DIR}/dds/include")
target_link_libraries(swarm_fuzz_codec PUBLIC swarm_messages PRIVATE swarm_idl swarm_faults swarm_wire CycloneDDS::ddsc)
add_executable(write_wire_seeds write_wire_seeds.cpp)
target_link_libraries(write_wire_seeds PRIVATE swarm_fuzz_codec)
set(wire_seeds "${SWARM_FUZZ_WORK}/wire/seeds")
add_custom_command(OUTPUT "${wire_seeds}/.written"
                   COMMAND write_wire_seeds "${wire_seeds}"
                   COMMAND ${CMAKE_COMMAND} -E touch "${wire_seeds}/.written"
                   DEPENDS write_wire_seeds
                   COMMENT "Writing the wire fuzzer's seeds (samples of every topic, the hostile peer's attacks)")
add_custom_target(wire_seeds ALL DEPENDS "${wire_seeds}/.written")

swarm_add_fuzzer(wire SOURCES wire_fuzzer.cpp LIBS swarm_wire swarm_fuzz_codec
                 SEEDS "${wire_seeds}" "${CMAKE_CURRENT_SOURCE_DIR}/regressions/wire")
