# Loopback DDS integration tests (label integration). Each test uses its own DDS domain id so
# ctest -j2 can run them side by side; every wait is bounded. SANITIZERS: also built and run
# under ASan + UBSan by the asan preset (the churn test's 10,000 ids are left to the release
# and TSan runs: under ASan its timing bounds would measure the sanitizer).
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
# The daemon as a process: these need the executables built first.
fuzzynav_add_gtest(NAME test_integration_daemon LABEL integration SANITIZERS TIMEOUT 120
  SOURCES daemon_test.cpp raw_sonar_writer.cpp
  LIBS fuzzynav::transport fuzzynav::idl_fastdds fuzzynav::test_support)
add_dependencies(test_integration_daemon fuzzynavd fuzzynav-ctl)
fuzzynav_add_gtest(NAME test_integration_closed_loop LABEL integration SANITIZERS TIMEOUT 240
  SOURCES closed_loop_test.cpp
  LIBS fuzzynav::transport fuzzynav::test_support)
add_dependencies(test_integration_closed_loop fuzzynavd fuzzynav-sim)
# Event-triggered mode, slot expiry and fault injection (domains 175-189).
fuzzynav_add_gtest(NAME test_integration_event_mode LABEL integration SANITIZERS TIMEOUT 60
  SOURCES event_mode_test.cpp
  LIBS fuzzynav::transport fuzzynav::test_support)
add_dependencies(test_integration_event_mode fuzzynavd)
fuzzynav_add_gtest(NAME test_integration_robot_churn LABEL integration TIMEOUT 90
  SOURCES robot_churn_test.cpp raw_sonar_writer.cpp
  LIBS fuzzynav::transport fuzzynav::idl_fastdds fuzzynav::test_support)
add_dependencies(test_integration_robot_churn fuzzynavd)
fuzzynav_add_gtest(NAME test_integration_fault_injection LABEL integration SANITIZERS TIMEOUT 90
  SOURCES fault_injection_test.cpp
  LIBS fuzzynav::transport fuzzynav::test_support)
add_dependencies(test_integration_fault_injection fuzzynavd fuzzynav-sim)
# An oversized scan on the wire from a raw Cyclone DDS writer, against a daemon on each backend.
if(FUZZYNAV_WITH_FASTDDS AND FUZZYNAV_WITH_CYCLONEDDS)
  fuzzynav_add_gtest(NAME test_integration_oversized_scan LABEL integration SANITIZERS TIMEOUT 120
    SOURCES oversized_scan_test.cpp raw_sonar_writer_cyclonedds.cpp
    LIBS fuzzynav::transport fuzzynav::transport_cyclonedds fuzzynav::idl_cyclonedds
         fuzzynav::test_support)
  add_dependencies(test_integration_oversized_scan fuzzynavd)
endif()
# Hot standby (issue 23): two daemons, EXCLUSIVE ownership of the commands, the primary SIGKILLed
# and SIGSTOPped mid-episode; the standby takes over (fuzzynav-ctl names it the owner), the robot
# reaches its goal with no stale stop and no gap over 0.4 s. One trial per pairing and kill kind
# (the benchmark's 20 trials: server/README "Hot standby"). Domain 214 (kHotStandby).
if(FUZZYNAV_WITH_FASTDDS AND FUZZYNAV_WITH_CYCLONEDDS)
  add_test(NAME hot_standby_failover
    COMMAND ${PROJECT_SOURCE_DIR}/tests/failover/hot_standby_failover.sh
            --bin ${CMAKE_BINARY_DIR}/bin --src ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/hot_standby_failover --trials 1
            --pairings f/f/f,c/c/c,f/c/c --domain 214 --check-gap 0.4 --check-owner)
  set_tests_properties(hot_standby_failover PROPERTIES LABELS integration TIMEOUT 300)
endif()
# A fleet split among daemons (issue 23): 3 shards by robot id hash (robots.shard), each with a
# primary and a standby; 6 simulated robots; a primary SIGKILLed mid-episode, in 3 trials each
# shard's once (daemons f/f, c/c, f/c): every robot reaches its goal with no stale stop and no
# gap over 0.4 s, the killed shard's robots are then owned by its standby, and no daemon serves
# another shard's robot (server/README "Fleets"). About 40 s. The 0.4 s bound is the hot
# standby test's: the ≤ 0.15 s target is measured by running the script with --check-gap 0.15
# on an unloaded machine (figures in server/README); with 13 processes on two cores beside
# other tests a robot of a shard that lost nothing reached 169 ms once.
# Domain 20 (kFleetShards).
if(FUZZYNAV_WITH_FASTDDS AND FUZZYNAV_WITH_CYCLONEDDS)
  add_test(NAME fleet_shards_failover
    COMMAND ${PROJECT_SOURCE_DIR}/tests/failover/fleet_shards.sh
            --bin ${CMAKE_BINARY_DIR}/bin --src ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/fleet_shards --trials 3 --domain 20
            --check-gap 0.4)
  # 13 processes: it takes both cores of the CI host, so ctest -j2 runs nothing beside it.
  set_tests_properties(fleet_shards_failover PROPERTIES LABELS integration TIMEOUT 180 PROCESSORS 2)
endif()
# Hot standby across hosts (issue 23): primary, standby and robot each in a network namespace of
# their own, joined by veth pairs to a bridge, on a subnet that exists only in those namespaces;
# the primary SIGKILLed mid-episode per pairing (f/f/f, c/c/c, c/c/f): goal reached, no stale
# stop, no gap over 0.4 s (the hot standby test's bound; the 0.15 s target: server/README), and
# the veths carried the traffic. Needs root: without `ip netns`
# it skips (exit 77). Domains 10-12 (kNetnsHosts).
if(FUZZYNAV_WITH_FASTDDS AND FUZZYNAV_WITH_CYCLONEDDS)
  add_test(NAME netns_hosts_failover
    COMMAND ${PROJECT_SOURCE_DIR}/tests/failover/netns_hosts.sh
            --bin ${CMAKE_BINARY_DIR}/bin --src ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/netns_hosts_failover
            --pairings f/f/f,c/c/c,c/c/f --domain 10 --check-gap 0.4)
  set_tests_properties(netns_hosts_failover PROPERTIES LABELS integration TIMEOUT 120
    SKIP_RETURN_CODE 77)
endif()
# Fast DDS Discovery Server: fuzzynavd, fuzzynav-sim and fuzzynav-ctl as clients of a
# `fastdds discovery` server on 127.0.0.1 (port 11816): no match while it is not running, an
# episode to the goal once it is. Skips (exit 77) without fastdds-tools. Domain 16
# (kDiscoveryServer).
if(FUZZYNAV_WITH_FASTDDS)
  add_test(NAME discovery_server
    COMMAND ${PROJECT_SOURCE_DIR}/tests/discovery_server/discovery_server.sh
            --bin ${CMAKE_BINARY_DIR}/bin --src ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_CURRENT_BINARY_DIR}/discovery_server --domain 16 --port 11816)
  set_tests_properties(discovery_server PROPERTIES LABELS integration TIMEOUT 120
    SKIP_RETURN_CODE 77)
endif()
