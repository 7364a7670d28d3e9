# Test support shared by every suite: the global allocation counter.
add_library(fuzzynav_alloc_counter STATIC alloc_counter.cpp)
add_library(fuzzynav::alloc_counter ALIAS fuzzynav_alloc_counter)
target_include_directories(fuzzynav_alloc_counter PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_alloc_counter PRIVATE fuzzynav::options)

fuzzynav_add_gtest(NAME test_alloc_counter LABEL unit
  SOURCES alloc_counter_test.cpp LIBS fuzzynav::alloc_counter)
