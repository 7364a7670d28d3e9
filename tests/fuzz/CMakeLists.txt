# libFuzzer targets (clang only; `cmake --preset fuzz`). Nothing here is built unless
# FUZZYNAV_FUZZ is ON, so the release and ASan builds need no clang.
#   fuzz_rule_base     FLL/FIS/FCL text -> fuzzylite importer -> compiler -> evaluation,
#                      cross-checked against fl::Engine::process()
#   fuzz_config        planner YAML and fuzzynavd YAML -> loaders -> planner -> one step
#   fuzz_planner_step  bytes decoded as sonar/pose/goal samples -> input validation ->
#                      planner step; the command must be finite and within the limits
# ctest label `fuzz`: a fixed-count run per target, and a replay of its seed corpus and
# regressions.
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

# The ctest run of each target (label `fuzz`, part of the README's test command) is a fixed
# number of inputs from a fixed seed on a fresh working corpus: the same commit gives the same
# verdict on every machine and in every build tree. Counts per target below (about 30-60 s
# each on the 2-core CI machine).
set(FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the ctest runs")
# Exploration is separate (not run by ctest): `cmake --build --preset fuzz --target fuzz_explore`
# fuzzes every target for FUZZ_EXPLORE_SECONDS with a new random seed, growing a persistent
# corpus in build/fuzz/tests/fuzz/explore/<target>/corpus; a finding's reproducer lands in
# .../artifacts/ and becomes a regression input once fixed (see README.md).
set(FUZZ_EXPLORE_SECONDS 600 CACHE STRING "Length of each target's exploration run, seconds")
set(_server ${PROJECT_SOURCE_DIR}/server)

add_custom_target(fuzz_targets)
add_custom_target(fuzz_explore)

# fuzz_target(NAME <name> RUNS <inputs of the ctest run> SOURCES ... LIBS ...)
function(fuzz_target)
  cmake_parse_arguments(F "" "NAME;RUNS" "SOURCES;LIBS" ${ARGN})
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
  set(explore ${CMAKE_CURRENT_BINARY_DIR}/explore/${F_NAME})
  file(MAKE_DIRECTORY ${work}/artifacts)  # the replay writes here too (it may run first)
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${F_NAME}.dict)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/${F_NAME}.dict)
  endif()
  set(env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
          "UBSAN_OPTIONS=print_stacktrace=1")
  # Reproducible: F_RUNS inputs from FUZZ_SEED, fresh working corpus (run_fixed.cmake).
  add_test(NAME ${F_NAME}_run
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${F_NAME}> -DWORK=${work} -DSEEDS=${seeds}
            -DRUNS=${F_RUNS} -DSEED=${FUZZ_SEED} -DDICT=${dict}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fixed.cmake)
  # -runs=0: execute every input of the folders once, then stop.
  add_test(NAME ${F_NAME}_replay
    COMMAND ${F_NAME} -runs=0 -timeout=10 -rss_limit_mb=2048 -artifact_prefix=${work}/artifacts/
            ${seeds} ${regressions})
  set_tests_properties(${F_NAME}_run ${F_NAME}_replay PROPERTIES LABELS fuzz ENVIRONMENT "${env}")
  set_tests_properties(${F_NAME}_run PROPERTIES TIMEOUT 300)
  set_tests_properties(${F_NAME}_replay PROPERTIES TIMEOUT 120)

  # Exploration: time-boxed, random seed, persistent corpus (machine-dependent by design).
  set(d)
  if(dict)
    set(d -dict=${dict})
  endif()
  add_custom_target(${F_NAME}_explore
    COMMAND ${CMAKE_COMMAND} -E make_directory ${explore}/corpus ${explore}/artifacts
    COMMAND ${CMAKE_COMMAND} -E env ${env}
            $<TARGET_FILE:${F_NAME}> -seed=0 -max_total_time=${FUZZ_EXPLORE_SECONDS} -timeout=10
            -rss_limit_mb=2048 ${d} -print_final_stats=1 -artifact_prefix=${explore}/artifacts/
            ${explore}/corpus ${seeds}
    DEPENDS ${F_NAME} USES_TERMINAL VERBATIM)
  add_dependencies(fuzz_explore ${F_NAME}_explore)
endfunction()

fuzz_target(NAME fuzz_rule_base RUNS 1000 SOURCES fuzz_rule_base.cpp LIBS fuzzynav::fuzzy)

# fuzzynavd.yaml's loader lives in server/ (middleware-gated), but neither it nor the
# transport options it fills include DDS: compile those sources straight in.
fuzz_target(NAME fuzz_config RUNS 400
  SOURCES fuzz_config.cpp
          ${_server}/config/daemon_config.cpp
          ${_server}/transport/topics.cpp
          ${_server}/transport/transport_config.cpp ${_server}/transport/ros2/ros2_profile.cpp
          ${_server}/transport/endpoint_plan.cpp
          ${_server}/transport/config_search.cpp
          ${_server}/transport/robot_share.cpp
  LIBS fuzzynav::planner fuzzynav::params Threads::Threads)
target_compile_definitions(fuzz_config PRIVATE
  FUZZYNAV_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# Sample validation (server/control/input_validation.cpp) has no DDS dependency either.
fuzz_target(NAME fuzz_planner_step RUNS 6000
  SOURCES fuzz_planner_step.cpp ${_server}/control/input_validation.cpp
  LIBS fuzzynav::planner)
