# fuzzynav-bench-planner: per-step time of the fuzzy planner, APF and VFH+ at 16, 64 and 180
# readings, printed side by side. bench-smoke runs it briefly so it keeps working.
add_executable(fuzzynav-bench-planner planner_bench.cpp)
target_link_libraries(fuzzynav-bench-planner PRIVATE fuzzynav::planner benchmark::benchmark
  fuzzynav::options)
target_compile_definitions(fuzzynav-bench-planner PRIVATE
  FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench_planner_smoke
  COMMAND fuzzynav-bench-planner --benchmark_min_time=0.01)
set_tests_properties(bench_planner_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120)
