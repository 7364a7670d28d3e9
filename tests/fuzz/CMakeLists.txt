# libFuzzer targets (clang only; `cmake --preset fuzz`). Nothing here is built unless
# FUZZYNAV_FUZZ is ON, so the release and ASan builds need no clang.
#   fuzz_rule_base     FLL/FIS/FCL text -> fuzzylite importer -> compiler -> evaluation,
#                      cross-checked against fl::Engine::process()
#   fuzz_config        planner YAML and fuzzynavd YAML -> loaders -> planner -> one step
#   fuzz_planner_step  bytes decoded as sonar/pose/goal samples -> input validation ->
#                      planner step; the command must be finite and within the limits
# ctest label `fuzz`: a 60 s run per target, and a replay of its seed corpus and regressions.
option(FUZZYNAV_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(NOT FUZZYNAV_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FUZZYNAV_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

# Coverage feedback from our own libraries too, not only from the harness sources
# (fuzzylite and yaml-cpp are Debian's uninstrumented builds).
foreach(lib fuzzynav_fuzzy fuzzynav_params fuzzynav_planner)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(FUZZ_SECONDS 60 CACHE STRING "Length of each fuzz target's ctest run, seconds")
# A fixed seed makes the ctest run reproducible: the same tree explores the same inputs first,
# so a red run is caused by a change and replays with the same command. 0 = a new random seed
# per run (exploration: `cmake --preset fuzz -DFUZZ_SEED=0`).
set(FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the ctest runs (0: random)")
set(_server ${PROJECT_SOURCE_DIR}/server)

add_custom_target(fuzz_targets)

# fuzz_target(NAME <name> SOURCES ... LIBS ...)
function(fuzz_target)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${F_NAME} ${F_SOURCES})
  target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${F_NAME} PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS} fuzzynav::options)
  target_compile_definitions(${F_NAME} PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzz_targets ${F_NAME})

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_NAME})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${F_NAME})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${F_NAME})
  file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${F_NAME}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${F_NAME}.dict)
  endif()
  # New inputs go to the build tree's corpus (first folder); the seeds are only read.
  add_test(NAME ${F_NAME}_run
    COMMAND ${F_NAME} -seed=${FUZZ_SEED} -max_total_time=${FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 ${dict}
            -print_final_stats=1 -artifact_prefix=${work}/artifacts/ ${work}/corpus ${seeds})
  # -runs=0: execute every input of the folders once, then stop.
  add_test(NAME ${F_NAME}_replay
    COMMAND ${F_NAME} -runs=0 -timeout=10 -rss_limit_mb=2048 -artifact_prefix=${work}/artifacts/
            ${seeds} ${regressions})
  set_tests_properties(${F_NAME}_run ${F_NAME}_replay PROPERTIES LABELS fuzz
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1")
  set_tests_properties(${F_NAME}_run PROPERTIES TIMEOUT 300)
  set_tests_properties(${F_NAME}_replay PROPERTIES TIMEOUT 120)
endfunction()

fuzz_target(NAME fuzz_rule_base SOURCES fuzz_rule_base.cpp LIBS fuzzynav::fuzzy)

# fuzzynavd.yaml's loader lives in server/ (middleware-gated), but neither it nor the
# transport options it fills include DDS: compile those sources straight in.
fuzz_target(NAME fuzz_config
  SOURCES fuzz_config.cpp
          ${_server}/config/daemon_config.cpp
          ${_server}/transport/transport.cpp
          ${_server}/transport/transport_config.cpp
          ${_server}/transport/config_search.cpp
  LIBS fuzzynav::planner fuzzynav::params Threads::Threads)
target_compile_definitions(fuzz_config PRIVATE
  FUZZYNAV_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# Sample validation (server/control/input_validation.cpp) has no DDS dependency either.
fuzz_target(NAME fuzz_planner_step
  SOURCES fuzz_planner_step.cpp ${_server}/control/input_validation.cpp
  LIBS fuzzynav::planner)
