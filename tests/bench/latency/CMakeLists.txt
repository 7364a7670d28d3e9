# tests/bench/latency: fuzzynav-bench, the latency/deadline/scale/memory/soak benchmark of the
# real fuzzynavd (a child process) over the real transport. Needs the middleware.
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()

# The raw DDS echo peers: one library per vendor, since fastddsgen and idlc both generate a
# fuzzynav_msgs.h and each must only see its own.
set(_pong_libs)
set(_pong_defs)
if(TARGET fuzzynav::idl_fastdds)
  add_library(fuzzynav_bench_pong_fastdds STATIC pong_fastdds.cpp)
  target_include_directories(fuzzynav_bench_pong_fastdds PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
  target_link_libraries(fuzzynav_bench_pong_fastdds PRIVATE fuzzynav::idl_fastdds fuzzynav::options)
  list(APPEND _pong_libs fuzzynav_bench_pong_fastdds)
  list(APPEND _pong_defs FUZZYNAV_BENCH_HAVE_FASTDDS)
endif()
if(TARGET fuzzynav::idl_cyclonedds)
  add_library(fuzzynav_bench_pong_cyclonedds STATIC pong_cyclonedds.cpp)
  target_include_directories(fuzzynav_bench_pong_cyclonedds PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
  target_link_libraries(fuzzynav_bench_pong_cyclonedds
    PRIVATE fuzzynav::idl_cyclonedds fuzzynav::transport_cyclonedds fuzzynav::options)
  list(APPEND _pong_libs fuzzynav_bench_pong_cyclonedds)
  list(APPEND _pong_defs FUZZYNAV_BENCH_HAVE_CYCLONEDDS)
endif()

add_executable(fuzzynav-bench
  main.cpp distribution.cpp report.cpp bench_env.cpp cyclictest.cpp daemon_timing.cpp
  mode_loop.cpp mode_e2e.cpp mode_fleet.cpp mode_scale.cpp mode_soak.cpp)
target_include_directories(fuzzynav-bench PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
target_compile_definitions(fuzzynav-bench PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ${_pong_defs})
target_link_libraries(fuzzynav-bench PRIVATE ${_pong_libs} fuzzynav::transport fuzzynav::test_support fuzzynav::util
  CLI11::CLI11 yaml-cpp fuzzynav::options)
add_dependencies(fuzzynav-bench fuzzynavd)

# The tool's own arithmetic (percentiles, cyclictest parse, JSON, SVG).
fuzzynav_add_gtest(NAME bench_latency_tools_test LABEL unit
  SOURCES bench_tools_test.cpp distribution.cpp report.cpp cyclictest.cpp
  LIBS fuzzynav::test_support)

# bench-smoke: each mode for a few seconds against the real daemon, so the tool keeps working
# (the figures come from full runs: README, Benchmarks). A run passes when the tool exits 0
# and prints a non-zero figure in its table (loop, e2e: in a verdict row;
# tests/bench/run_smoke.cmake); the targets are reported, never asserted (timings are not
# tests).
set(_smoke_out ${PROJECT_BINARY_DIR}/bench_latency_smoke)
function(fuzzynav_bench_smoke name regex)
  add_test(NAME bench_latency_${name}_smoke
    COMMAND ${CMAKE_COMMAND} "-DREGEX=${regex}" -P ${PROJECT_SOURCE_DIR}/tests/bench/run_smoke.cmake
            -- $<TARGET_FILE:fuzzynav-bench> ${ARGN} --json ${_smoke_out}/${name}.json
            --md ${_smoke_out}/${name}.md --svg-dir ${_smoke_out}/svg)
  set_tests_properties(bench_latency_${name}_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120
    RUN_SERIAL TRUE)
endfunction()
# loop and e2e: two runs, so the median path is taken; the line matched is the verdict row, its
# median (loop: the p99 ratio after the row's empty cells; e2e: the margin, which may be
# negative) a non-zero figure, not n/a.
fuzzynav_bench_smoke(loop "\\| 10 ms \\| median of 2 \\| verdict[^|]*\\|(  \\|)+ [0-9.]*[1-9]"
  loop --seconds 2 --periods-ms 10 --repeat 2)
# e2e: the event verdict row and, after it, the fleet-load verdict row (20 robots, a process of
# their own: short), each with a non-zero median margin.
fuzzynav_bench_smoke(e2e
  "\\| fastdds \\| shm \\| median of 2 \\|  \\|  \\| -?[0-9.]*[1-9].*\\| fastdds \\| shm \\| fleet: median of 2 \\|  \\|  \\| -?[0-9.]*[1-9]"
  e2e --backend fastdds --transports shm --samples 100 --repeat 2 --fleet-robots 20)
# A stop ends the tool: SIGTERM 6 s into an e2e run with a fleet row (3,000 samples: the stop
# lands in a path that is measuring); exit 0 on its own within 45 s, no process of the run
# left (tests/bench/sigterm_smoke.sh).
add_test(NAME bench_latency_e2e_sigterm_smoke
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/sigterm_smoke.sh $<TARGET_FILE:fuzzynav-bench>
          e2e --backend fastdds --transports shm --samples 3000 --repeat 1 --fleet-robots 20)
set_tests_properties(bench_latency_e2e_sigterm_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120
  RUN_SERIAL TRUE)
# scale: the 4-robot window's row with all 4 active (its verdict may be "not clean" on a busy
# CI machine; the smoke test checks the mode runs and measures, not the figure's value).
fuzzynav_bench_smoke(scale "\\| 4 \\| 4 \\| [0-9]+ \\|"
  scale --start-robots 4 --max-robots 4 --seconds 1)
fuzzynav_bench_smoke(memory "\\| 4 robots at 20 Hz \\| [1-9]" memory --robots 4 --seconds 1)
fuzzynav_bench_smoke(soak "\\| loop cycles \\| [1-9]"
  soak --seconds 3 --sample-interval 1 --robots 2)
