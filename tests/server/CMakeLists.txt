# Unit tests of fuzzynavd (label unit): the control loop through the real ports, histograms,
# staleness, validation, config.
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
fuzzynav_add_gtest(NAME test_server_control LABEL unit
  SOURCES control_loop_test.cpp
  LIBS fuzzynav::server_control)
fuzzynav_add_gtest(NAME test_server_input_validation LABEL unit
  SOURCES input_validation_test.cpp
  LIBS fuzzynav::server_control)
fuzzynav_add_gtest(NAME test_server_timing LABEL unit
  SOURCES timing_histogram_test.cpp
  LIBS fuzzynav::server_control fuzzynav::alloc_counter)
fuzzynav_add_gtest(NAME test_server_timing_report LABEL unit
  SOURCES timing_report_test.cpp
  LIBS fuzzynav::server_control)
fuzzynav_add_gtest(NAME test_server_config LABEL unit
  SOURCES daemon_config_test.cpp
  LIBS fuzzynav::server_config)
fuzzynav_add_gtest(NAME test_server_control_alloc LABEL unit
  SOURCES control_alloc_test.cpp
  LIBS fuzzynav::server_control fuzzynav::sim_sensor fuzzynav::alloc_counter fuzzynav::replay)
