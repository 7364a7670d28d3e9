# The Debian package, extracted into a temporary root: layout, unit/paths/user consistency,
# systemd-analyze verdicts, and a closed-loop episode of the installed daemon and simulator.
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
add_test(NAME deploy.package_closed_loop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.package_closed_loop PROPERTIES
  LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)
