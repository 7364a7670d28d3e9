# tests/: unit (label unit), loopback DDS integration (integration), benchmark smoke runs
# (bench-smoke), benchmarks (bench/), fuzz targets (fuzz/).
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# fuzzynav_add_gtest(NAME <name> LABEL <unit|integration|bench-smoke> SOURCES ... LIBS ...)
# One GoogleTest binary; every TEST becomes one ctest test carrying the label.
function(fuzzynav_add_gtest)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} fuzzynav::options GTest::gtest GTest::gtest_main)
  target_include_directories(${T_NAME} PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
  target_compile_definitions(${T_NAME} PRIVATE
    FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FUZZYNAV_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FUZZYNAV_BARN_DIR="${FUZZYNAV_BARN_DIR}")
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

foreach(part support fuzzy planner sim realtime transport server integration interop security deploy bench fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
