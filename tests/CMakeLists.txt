# tests/: unit (label unit), loopback DDS integration (integration), benchmark smoke runs
# (bench-smoke), benchmarks (bench/), fuzz targets (fuzz/).
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# fuzzynav_add_gtest(NAME <name> LABEL <unit|integration|bench-smoke> [SANITIZERS]
#                    SOURCES ... LIBS ...)
# One GoogleTest binary; every TEST becomes one ctest test carrying the label. Unit tests, and
# integration tests marked SANITIZERS, are what the asan preset builds (target
# sanitizer_tests) and runs: the daemon and its tools as processes too (their targets are
# dependencies of the integration tests that start them).
function(fuzzynav_add_gtest)
  cmake_parse_arguments(T "SANITIZERS" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(T_LABEL STREQUAL "unit" OR T_SANITIZERS)
    set_property(GLOBAL APPEND PROPERTY FUZZYNAV_SANITIZER_TARGETS ${T_NAME})
  endif()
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

# fuzzynav_built_backends(<var>): the DDS backends of this build, comma-separated (for the
# shell-driven tests that take them as an argument).
function(fuzzynav_built_backends var)
  set(_list "")
  foreach(_b fastdds cyclonedds)
    string(TOUPPER ${_b} _B)
    if(FUZZYNAV_WITH_${_B})
      list(APPEND _list ${_b})
    endif()
  endforeach()
  list(JOIN _list "," _list)
  set(${var} "${_list}" PARENT_SCOPE)
endfunction()

foreach(part support fuzzy planner sim realtime transport server unit tools mcap_readers record integration interop security deploy bench fuzz viz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
# The ROS 2 profile on the wire, encoded and decoded by @foxglove's ROS 2 libraries (issue 19).
add_subdirectory(ros2_wire)
# fuzzynav-viz end to end: @foxglove/ws-protocol's client and the page in Chromium (issue 21).
add_subdirectory(viz_live)

# What the asan preset builds and runs (ctest labels unit, integration and replay; an integration
# binary not built here shows as <name>_NOT_BUILT without a label, so the preset skips it).
get_property(_sanitizer_targets GLOBAL PROPERTY FUZZYNAV_SANITIZER_TARGETS)
add_custom_target(sanitizer_tests)
add_dependencies(sanitizer_tests ${_sanitizer_targets})
# Unit tests run the tools too; the replay label runs fuzzynav-sim --record, fuzzynavd's record:
# and fuzzynav-replay as processes.
foreach(_tool fuzzynav-fis fuzzynavd fuzzynav-ctl fuzzynav-viz fuzzynav-sim fuzzynav-replay)
  if(TARGET ${_tool})
    add_dependencies(sanitizer_tests ${_tool})
  endif()
endforeach()
