# tests/sim: the simulator's world, geometry, sensor, kinematics, metrics, episode, report and
# configuration tests, and moving obstacles and their world generator (label unit, a few
# seconds in all).
fuzzynav_add_gtest(NAME test_sim LABEL unit
  SOURCES world_test.cpp geometry_test.cpp sensor_test.cpp kinematics_test.cpp metrics_test.cpp
          episode_test.cpp report_test.cpp mover_test.cpp dynamic_worlds_test.cpp
          mover_episode_test.cpp
  LIBS fuzzynav::sim_episode fuzzynav::sim_report fuzzynav::alloc_counter)
fuzzynav_add_gtest(NAME test_sim_app LABEL unit
  SOURCES sim_config_test.cpp bench_test.cpp moving_avoidance_test.cpp
  LIBS fuzzynav::sim_app)

# fuzzynav-sim worlds dynamic as a process: the shipped worlds come back byte for byte.
add_test(NAME sim_worlds_dynamic_cli
  COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:fuzzynav-sim> -DSRC=${PROJECT_SOURCE_DIR}
          -DBARN=${FUZZYNAV_BARN_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/worlds_cli
          -P ${CMAKE_CURRENT_SOURCE_DIR}/worlds_cli.cmake)
set_tests_properties(sim_worlds_dynamic_cli PROPERTIES LABELS unit TIMEOUT 120)
