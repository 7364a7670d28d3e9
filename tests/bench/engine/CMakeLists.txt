# fuzzynav-bench-engine: fuzzylite vs the compiled engine on the Debian examples and a
# paper-like rule base; prints the per-engine ratio. Smoke-run under ctest (bench-smoke).
add_executable(fuzzynav-bench-engine bench_engine.cpp)
target_link_libraries(fuzzynav-bench-engine PRIVATE fuzzynav::fuzzy benchmark::benchmark
                                                    fuzzynav::options)
target_compile_definitions(fuzzynav-bench-engine PRIVATE
  FUZZYNAV_BENCH_ENGINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_test(NAME bench_smoke_engine
  COMMAND fuzzynav-bench-engine --benchmark_min_time=0.002 --interleave_s=0.01)
set_tests_properties(bench_smoke_engine PROPERTIES LABELS bench-smoke TIMEOUT 120)

# fuzzynav-engine-calls: N evaluations of one rule base, for callgrind instruction counts.
add_executable(fuzzynav-engine-calls engine_calls.cpp)
target_link_libraries(fuzzynav-engine-calls PRIVATE fuzzynav::fuzzy fuzzynav::options)
