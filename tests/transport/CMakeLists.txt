# The transport (server/transport and the backends' wire files). Ports and plan: label unit, no
# DDS. Loopback: label integration, its own DDS domain (tests/support/domain_ids.hpp).
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
fuzzynav_add_gtest(NAME test_transport_ports LABEL unit
  SOURCES inbox_test.cpp outbox_test.cpp endpoint_plan_test.cpp make_transport_test.cpp
          ros2_profile_test.cpp robot_share_test.cpp
  LIBS fuzzynav::transport fuzzynav::alloc_counter)
if(TARGET fuzzynav_transport_fastdds)
  fuzzynav_add_gtest(NAME test_transport_fastdds_wire LABEL unit
    SOURCES fastdds_wire_test.cpp fastdds_transports_test.cpp
            ${PROJECT_SOURCE_DIR}/server/fastdds/wire.cpp
            ${PROJECT_SOURCE_DIR}/server/fastdds/participant_transports.cpp
    LIBS fuzzynav::transport_core fuzzynav::idl_fastdds)
endif()
if(TARGET fuzzynav_transport_cyclonedds)
  fuzzynav_add_gtest(NAME test_transport_cyclonedds_wire LABEL unit
    SOURCES cyclonedds_wire_test.cpp ${PROJECT_SOURCE_DIR}/server/cyclonedds/wire.cpp
    LIBS fuzzynav::transport_core fuzzynav::idl_cyclonedds fuzzynav::alloc_counter)
endif()
fuzzynav_add_gtest(NAME test_transport_loopback LABEL integration SANITIZERS TIMEOUT 120
  SOURCES transport_loopback_test.cpp
  LIBS fuzzynav::transport fastrtps)
