# fuzzynavd's ROS 2 profile on the wire, by implementations nobody here wrote (issue 19): inputs
# encoded and outputs decoded by @foxglove/rosmsg2-serialization with the ROS 2 Jazzy
# definitions of @foxglove/rosmsg-msgs-common (Node.js >= 20, versions pinned by
# package-lock.json), moved over DDS by fuzzynav-ros2-raw (tests/tools), a Fast DDS participant
# that knows no types. Every daemon backend built; DDS domain 192 (tests/support/domain_ids.hpp).
# The asan preset runs it too (label integration): the daemon under ASan+UBSan on ROS input.
if(NOT FUZZYNAV_WITH_MIDDLEWARE OR NOT TARGET fuzzynavd OR NOT TARGET fuzzynav-ros2-raw)
  return()
endif()
fuzzynav_built_backends(_backends)
set_property(GLOBAL APPEND PROPERTY FUZZYNAV_SANITIZER_TARGETS fuzzynav-ros2-raw)
add_test(NAME ros2_wire_foxglove
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2_wire_e2e.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work $<TARGET_FILE:fuzzynavd>
          $<TARGET_FILE:fuzzynav-ros2-raw> ${_backends})
set_tests_properties(ros2_wire_foxglove PROPERTIES LABELS integration TIMEOUT 300)
