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
