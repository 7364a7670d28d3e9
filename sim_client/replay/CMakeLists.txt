# sim_client/replay: fuzzynav-replay (issue 20), the recorded planner cycles of an MCAP file
# stepped through core's planner again. No middleware.
add_library(fuzzynav_replay STATIC replay.cpp)
add_library(fuzzynav::replay ALIAS fuzzynav_replay)
target_include_directories(fuzzynav_replay PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_replay PUBLIC fuzzynav::record_cycles fuzzynav::planner
  PRIVATE fuzzynav::options)

add_executable(fuzzynav-replay main.cpp)
target_link_libraries(fuzzynav-replay PRIVATE fuzzynav::replay CLI11::CLI11 fuzzynav::options)
