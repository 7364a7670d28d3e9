# sim_client/sensor: sonar cones and narrow beams with seeded noise and dropouts.
add_library(fuzzynav_sim_sensor STATIC range_sensor.cpp)
add_library(fuzzynav::sim_sensor ALIAS fuzzynav_sim_sensor)
target_include_directories(fuzzynav_sim_sensor PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_sim_sensor PUBLIC fuzzynav::sim_world PRIVATE fuzzynav::options)
