# The Debian package, extracted into a temporary root: layout, unit/paths/user consistency,
# systemd-analyze verdicts, and a closed-loop episode of the installed daemon and simulator.
# The system test (label system): the package installed in a container booted with systemd,
# the units run for real (system_test.sh; skips with code 77 only where no container boots).
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
add_test(NAME deploy.package_closed_loop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.package_closed_loop PROPERTIES
  LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)

# The system test's DDS observer (and stand-in robot); not packaged.
add_executable(fuzzynav-systest-probe systest_probe.cpp)
target_link_libraries(fuzzynav-systest-probe PRIVATE fuzzynav::transport fuzzynav::sim_sensor CLI11::CLI11
                      fuzzynav::options)
add_test(NAME deploy.system_systemd
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system_test.sh ${PROJECT_BINARY_DIR}
          $<TARGET_FILE:fuzzynav-systest-probe>
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.system_systemd PROPERTIES
  LABELS system TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
