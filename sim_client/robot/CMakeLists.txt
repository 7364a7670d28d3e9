# sim_client/robot: unicycle and car-like kinematics with velocity and acceleration limits.
add_library(fuzzynav_sim_robot STATIC kinematics.cpp)
add_library(fuzzynav::sim_robot ALIAS fuzzynav_sim_robot)
target_include_directories(fuzzynav_sim_robot PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_sim_robot PUBLIC fuzzynav::geometry PRIVATE fuzzynav::options)
