add_library(fuzzynav_fuzzy_reference STATIC reference.cpp)
target_include_directories(fuzzynav_fuzzy_reference PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_fuzzy_reference PUBLIC fuzzynav::fuzzy PRIVATE fuzzynav::options)

fuzzynav_add_gtest(NAME test_fuzzy_engine LABEL unit
  SOURCES examples_test.cpp differential_test.cpp term_test.cpp import_test.cpp
  LIBS fuzzynav_fuzzy_reference fuzzynav::alloc_counter)

# fuzzynav-fis against the fuzzylite tool itself.
find_program(FUZZYLITE_TOOL fuzzylite)
set(_examples /usr/share/doc/fuzzylite/examples)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/fis_cli)
file(MAKE_DIRECTORY ${_work})
if(FUZZYLITE_TOOL)
  foreach(example mamdani/ObstacleAvoidance hybrid/tipper mamdani/Laundry tsukamoto/tsukamoto)
    foreach(decimals 3 9)
      string(REPLACE "/" "_" _name "${example}_${decimals}")
      add_test(NAME fuzzynav_fis_eval_${_name}
        COMMAND ${CMAKE_COMMAND} -DMODE=eval -DFUZZYLITE=${FUZZYLITE_TOOL}
                -DFIS=$<TARGET_FILE:fuzzynav-fis> -DFILE=${_examples}/${example}.fll
                -DINPUTS=${_examples}/${example}.fld -DDECIMALS=${decimals}
                -DWORK=${_work}/${_name} -P ${CMAKE_CURRENT_SOURCE_DIR}/fis_cli.cmake)
      file(MAKE_DIRECTORY ${_work}/${_name})
      set_tests_properties(fuzzynav_fis_eval_${_name} PROPERTIES LABELS unit)
    endforeach()
  endforeach()
endif()
foreach(mode check surface)
  add_test(NAME fuzzynav_fis_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DFIS=$<TARGET_FILE:fuzzynav-fis>
            -DFILE=${_examples}/hybrid/tipper.fll -DWORK=${_work}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fis_cli.cmake)
  set_tests_properties(fuzzynav_fis_${mode} PROPERTIES LABELS unit)
endforeach()

# The suites on the portable kernels (FUZZYNAV_SIMD=scalar; core/fuzzy/simd_kernels.hpp), the
# ones aarch64 runs: against fuzzylite again, bit for bit in BitExact mode. Names "scalar.*".
gtest_discover_tests(test_fuzzy_engine
  TEST_PREFIX scalar.
  TEST_FILTER "*FuzzyDifferential.*:*FuzzyExamples.*:FuzzySimd.*"
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT FUZZYNAV_SIMD=scalar
  DISCOVERY_TIMEOUT 60)

# The engine library cross-compiled for aarch64 (skipped without aarch64-linux-gnu-g++). The
# same check in every build, so only the unsanitized ones register it.
if(NOT FUZZYNAV_SANITIZE)
  find_path(FUZZYNAV_FUZZYLITE_HEADERS fl/Headers.h HINTS ${FUZZYLITE_INCLUDE_DIRS} REQUIRED)
  get_target_property(_fuzzy_dir fuzzynav_fuzzy SOURCE_DIR)
  get_target_property(_fuzzy_sources fuzzynav_fuzzy SOURCES)
  list(TRANSFORM _fuzzy_sources PREPEND ${_fuzzy_dir}/)
  get_target_property(_fuzzy_options fuzzynav_fuzzy COMPILE_OPTIONS)
  get_target_property(_warnings fuzzynav_options INTERFACE_COMPILE_OPTIONS)
  add_test(NAME fuzzy_aarch64_build
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/aarch64_build.sh ${CMAKE_CURRENT_BINARY_DIR}/aarch64
            ${FUZZYNAV_FUZZYLITE_HEADERS}/fl ${FUZZYNAV_INCLUDE_ROOT}
            -std=c++${CMAKE_CXX_STANDARD} -O2 ${_warnings} ${_fuzzy_options} -- ${_fuzzy_sources})
  set_tests_properties(fuzzy_aarch64_build PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
