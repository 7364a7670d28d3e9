add_library(fuzzynav_fuzzy_reference STATIC reference.cpp)
target_include_directories(fuzzynav_fuzzy_reference PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_fuzzy_reference PUBLIC fuzzynav::fuzzy PRIVATE fuzzynav::options)

fuzzynav_add_gtest(NAME test_fuzzy_engine LABEL unit
  SOURCES examples_test.cpp
  LIBS fuzzynav_fuzzy_reference fuzzynav::alloc_counter)
