# The real-time primitives (server/realtime), label unit: one source per primitive.
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
fuzzynav_add_gtest(NAME test_realtime LABEL unit
  SOURCES fixed_string_test.cpp latest_value_test.cpp spsc_queue_test.cpp doorbell_test.cpp
          robot_directory_test.cpp counters_test.cpp
  LIBS fuzzynav::realtime fuzzynav::alloc_counter)
