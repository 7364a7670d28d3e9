# tests/sim: the simulator's world, geometry, sensor, kinematics, metrics and episode tests.
fuzzynav_add_gtest(NAME test_sim LABEL unit
  SOURCES world_test.cpp geometry_test.cpp sensor_test.cpp kinematics_test.cpp metrics_test.cpp
          episode_test.cpp
  LIBS fuzzynav::sim_episode fuzzynav::alloc_counter)
