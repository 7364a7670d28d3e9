# tests/bench/sim: smoke run of `fuzzynav-sim bench` on two BARN worlds, every default
# configuration and both sensor layouts; the full bench command is in the README.
set(FUZZYNAV_BARN_DIR "/work/shared/data/barn" CACHE PATH "folder of the BARN world files")
add_test(NAME sim_bench_smoke
  COMMAND fuzzynav-sim bench
          --worlds ${FUZZYNAV_BARN_DIR}/world_001.txt ${FUZZYNAV_BARN_DIR}/world_002.txt
          --jobs 2 --out ${PROJECT_BINARY_DIR}/sim_bench_smoke)
set_tests_properties(sim_bench_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120
  PASS_REGULAR_EXPRESSION "simulated s per wall-clock s")
