# Test support shared by every suite: the global allocation counter; the one child-process
# helper (header-only helpers beside it: wait_until, sonar_ring, domain_ids).
add_library(fuzzynav_alloc_counter STATIC alloc_counter.cpp)
add_library(fuzzynav::alloc_counter ALIAS fuzzynav_alloc_counter)
target_include_directories(fuzzynav_alloc_counter PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_alloc_counter PRIVATE fuzzynav::options)

add_library(fuzzynav_test_support STATIC child_process.cpp)
add_library(fuzzynav::test_support ALIAS fuzzynav_test_support)
target_include_directories(fuzzynav_test_support PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_test_support PRIVATE fuzzynav::options)

fuzzynav_add_gtest(NAME test_alloc_counter LABEL unit
  SOURCES alloc_counter_test.cpp LIBS fuzzynav::alloc_counter)
