# fuzzynav-bench-record (issue 20): the control thread's cost of recording (a ControlLoop cycle
# with and without the recorder, side by side), the frame hand-off alone, and the writer's
# throughput and bytes per cycle. bench-smoke runs it briefly (exit 0 and the printed figure).
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
add_executable(fuzzynav-bench-record record_bench.cpp)
target_link_libraries(fuzzynav-bench-record PRIVATE fuzzynav::server_control fuzzynav::recorder
  fuzzynav::sim_sensor benchmark::benchmark fuzzynav::options)
target_include_directories(fuzzynav-bench-record PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
target_compile_definitions(fuzzynav-bench-record PRIVATE
  FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FUZZYNAV_BARN_DIR="${FUZZYNAV_BARN_DIR}")
add_test(NAME bench_record_smoke
  COMMAND ${CMAKE_COMMAND} "-DREGEX=recording_us_per_cycle [0-9.-]+ .*ratio [0-9.]+"
          -P ${PROJECT_SOURCE_DIR}/tests/bench/run_smoke.cmake
          -- $<TARGET_FILE:fuzzynav-bench-record> --benchmark_min_time=0.01
          --benchmark_filter=BM_LoopCycle|BM_PushCycle/readings:16)
set_tests_properties(bench_record_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120)
