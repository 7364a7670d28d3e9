# tests/bench/sim: the simulator's speed.
#  - fuzzynav-bench-sim (Google Benchmark): sonar and beam sweeps and the clearance query on a
#    BARN world;
#  - sim_bench_smoke: `fuzzynav-sim bench` on two BARN worlds, every default configuration and
#    both sensor layouts (it prints simulated seconds per wall-clock second). The full bench
#    command is in the README.
# FUZZYNAV_BARN_DIR: set at the top level (../shared/data/barn beside the repository).

add_executable(fuzzynav-bench-sim sim_bench.cpp)
target_link_libraries(fuzzynav-bench-sim PRIVATE fuzzynav::sim_sensor benchmark::benchmark
  fuzzynav::options)
add_test(NAME bench_sim_queries_smoke COMMAND fuzzynav-bench-sim --benchmark_min_time=0.01)
set_tests_properties(bench_sim_queries_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120
  ENVIRONMENT "FUZZYNAV_BARN_DIR=${FUZZYNAV_BARN_DIR}")

add_test(NAME sim_bench_smoke
  COMMAND ${CMAKE_COMMAND} "-DREGEX== [1-9][0-9]* simulated s per wall-clock s"
          -P ${PROJECT_SOURCE_DIR}/tests/bench/run_smoke.cmake
          -- $<TARGET_FILE:fuzzynav-sim> bench
          --worlds ${FUZZYNAV_BARN_DIR}/world_001.txt ${FUZZYNAV_BARN_DIR}/world_002.txt
          --jobs 2 --out ${PROJECT_BINARY_DIR}/sim_bench_smoke)
set_tests_properties(sim_bench_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120)
