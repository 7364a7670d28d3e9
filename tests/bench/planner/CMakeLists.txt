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
# fuzzynav-planner-steps: a fixed number of steps with an output checksum, for callgrind
# instruction counts and old-vs-new comparisons (usage in planner_steps.cpp).
add_executable(fuzzynav-planner-steps planner_steps.cpp)
target_link_libraries(fuzzynav-planner-steps PRIVATE fuzzynav::planner CLI11::CLI11
  fuzzynav::options)
target_compile_definitions(fuzzynav-planner-steps PRIVATE
  FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
