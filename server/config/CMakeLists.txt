# fuzzynav::server_config — fuzzynavd.yaml schema and loading (planner section via core/planner).
add_library(fuzzynav_server_config STATIC daemon_config.cpp)
add_library(fuzzynav::server_config ALIAS fuzzynav_server_config)
target_link_libraries(fuzzynav_server_config
  PUBLIC fuzzynav::transport_core fuzzynav::planner fuzzynav::params
  PRIVATE fuzzynav::options)
