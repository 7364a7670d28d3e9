# fuzzynav::server_control — the real-time control loop, input validation, timing histograms.
add_library(fuzzynav_server_control STATIC control_loop.cpp input_validation.cpp timing_report.cpp)
add_library(fuzzynav::server_control ALIAS fuzzynav_server_control)
target_link_libraries(fuzzynav_server_control
  PUBLIC fuzzynav::server_config fuzzynav::transport_core fuzzynav::planner fuzzynav::recorder
  PRIVATE fuzzynav::options)
