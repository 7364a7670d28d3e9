# Loopback DDS integration tests (label integration). Each test uses its own DDS domain id so
# ctest -j2 can run them side by side; every wait is bounded.
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
fuzzynav_add_gtest(NAME test_transport_loopback LABEL integration TIMEOUT 120
  SOURCES transport_loopback_test.cpp
  LIBS fuzzynav::transport)
