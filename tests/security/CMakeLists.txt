# DDS Security on both backends (label integration, loopback only). The development PKI is made
# at build time by deploy/pki/make-dev-pki.sh into this build folder: private keys never enter
# the source tree. Cyclone DDS 0.10 parses no domain id above 230 in governance and
# permissions, so these tests use domains 196 (transport), 197 (episode) and 30-35 (operator
# binding), each under its own ctest resource lock: the tests of one binary run one after the
# other.
if(NOT FUZZYNAV_WITH_MIDDLEWARE OR NOT FUZZYNAV_WITH_FASTDDS OR NOT FUZZYNAV_WITH_CYCLONEDDS)
  return()
endif()
find_program(FUZZYNAV_OPENSSL openssl REQUIRED)

set(_pki ${CMAKE_CURRENT_BINARY_DIR}/pki)
set(_script ${PROJECT_SOURCE_DIR}/deploy/pki/make-dev-pki.sh)
file(GLOB _templates CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/config/security/*.xml ${PROJECT_SOURCE_DIR}/config/security/*.xml.in
  ${PROJECT_SOURCE_DIR}/config/security/rules/*.xml)
add_custom_command(OUTPUT ${_pki}/governance.p7s ${_pki}/intruder/permissions_rogue.p7s
  COMMAND bash ${_script} ${_pki}
  DEPENDS ${_script} ${_templates}
  COMMENT "Development PKI for the DDS Security tests (${_pki})")
# The same with topic-level permissions only, for dds.security.bind_robots: false.
set(_pki_unbound ${CMAKE_CURRENT_BINARY_DIR}/pki_unbound)
add_custom_command(OUTPUT ${_pki_unbound}/governance.p7s
  COMMAND ${CMAKE_COMMAND} -E env FUZZYNAV_BIND_ROBOTS=0 bash ${_script} ${_pki_unbound}
  DEPENDS ${_script} ${_templates}
  COMMENT "Development PKI without per-robot partitions (${_pki_unbound})")
add_custom_target(fuzzynav_test_pki DEPENDS ${_pki}/governance.p7s ${_pki}/intruder/permissions_rogue.p7s
  ${_pki_unbound}/governance.p7s)

function(fuzzynav_security_test name domain timeout)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fuzzynav::transport fuzzynav::test_support fuzzynav::options
    GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
  target_compile_definitions(${name} PRIVATE
    FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FUZZYNAV_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FUZZYNAV_TEST_PKI_DIR="${_pki}" FUZZYNAV_TEST_PKI_UNBOUND_DIR="${_pki_unbound}")
  add_dependencies(${name} fuzzynav_test_pki)
  gtest_discover_tests(${name}
    PROPERTIES LABELS integration TIMEOUT ${timeout} RESOURCE_LOCK fuzzynav_dds_domain_${domain}
    DISCOVERY_TIMEOUT 60)
endfunction()

# Config keys, missing files and refused permissions; then who can talk to whom, in-process,
# on both backends and across vendors.
fuzzynav_security_test(test_security_transport 196 60
  security_config_test.cpp secure_transport_test.cpp robot_binding_test.cpp
  ros2_security_test.cpp)
# fuzzynavd, fuzzynav-sim and fuzzynav-ctl as processes, each with its own identity.
if(TARGET fuzzynavd AND TARGET fuzzynav-sim AND TARGET fuzzynav-ctl)
  fuzzynav_security_test(test_security_episode 197 120 secure_episode_test.cpp)
  add_dependencies(test_security_episode fuzzynavd fuzzynav-sim fuzzynav-ctl)
endif()
# Operators bound to their robots: an operator identity allowed only robot2 (operator2) tries to
# set robot1's goal and read its status, against a fuzzynavd of each backend (domains 30-35, a
# lock of their own).
if(TARGET fuzzynavd AND TARGET fuzzynav-ctl)
  fuzzynav_security_test(test_security_operator_binding 30 90 operator_binding_test.cpp)
  add_dependencies(test_security_operator_binding fuzzynavd fuzzynav-ctl)
endif()
# A robot identity moving its writer into another robot's partition at run time (raw Fast DDS
# API), against a Fast DDS and a Cyclone DDS service.
fuzzynav_security_test(test_security_partition_switch 196 60 partition_switch_test.cpp)
target_link_libraries(test_security_partition_switch PRIVATE fuzzynav::idl_fastdds)
