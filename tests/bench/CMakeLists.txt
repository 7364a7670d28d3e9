# Benchmarks (Google Benchmark and the fuzzynav-bench tool), one folder each. A short run of
# each is registered under the ctest label bench-smoke so the tools keep working.
foreach(part engine planner sim latency record)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
