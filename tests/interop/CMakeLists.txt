# Cross-vendor tests: the Cyclone DDS backend alone and against Fast DDS (label unit: loopback,
# a few seconds each), the closed loop in all four daemon/sim pairings and the RTPS wire
# capture (label integration). Each test has its own DDS domain id (200..231) so ctest -j2 is
# safe; every wait is bounded.
if(NOT FUZZYNAV_WITH_MIDDLEWARE OR NOT FUZZYNAV_WITH_CYCLONEDDS)
  return()
endif()
find_package(tinyxml2 REQUIRED)

fuzzynav_add_gtest(NAME test_interop_cyclone_config LABEL unit TIMEOUT 60
  SOURCES cyclone_config_test.cpp
  LIBS fuzzynav::transport_cyclonedds tinyxml2::tinyxml2)

if(FUZZYNAV_WITH_FASTDDS)
  fuzzynav_add_gtest(NAME test_interop_transport LABEL unit TIMEOUT 120
    SOURCES transport_interop_test.cpp fastdds_probe.cpp
    LIBS fuzzynav::transport fastrtps)
endif()

if(FUZZYNAV_WITH_FASTDDS)
  # Captures on lo with tshark: needs root or capture rights, else it skips with the reason.
  fuzzynav_add_gtest(NAME test_interop_wire LABEL integration TIMEOUT 180
    SOURCES wire_conformance_test.cpp child_process.cpp fastdds_probe.cpp
    LIBS fuzzynav::transport fastrtps)
endif()
