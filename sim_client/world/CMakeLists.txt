# sim_client/world: world files, the obstacle grid (distance, ray and cone queries), moving
# obstacles and the generator of moving-obstacle worlds.
add_library(fuzzynav_sim_world STATIC world.cpp obstacle_map.cpp trajectory.cpp moving_obstacles.cpp
  dynamic_worlds.cpp)
add_library(fuzzynav::sim_world ALIAS fuzzynav_sim_world)
target_include_directories(fuzzynav_sim_world PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_sim_world PUBLIC Eigen3::Eigen PRIVATE fuzzynav::options)
