# sim_client/episode: the episode loop, outcomes and per-episode metrics.
add_library(fuzzynav_sim_episode STATIC episode.cpp metrics.cpp)
add_library(fuzzynav::sim_episode ALIAS fuzzynav_sim_episode)
target_include_directories(fuzzynav_sim_episode PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_sim_episode
  PUBLIC fuzzynav::sim_world fuzzynav::sim_sensor fuzzynav::sim_robot fuzzynav::sim_link fuzzynav::geometry
  PRIVATE fuzzynav::options)
