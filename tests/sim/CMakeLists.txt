# tests/sim: the simulator's world, geometry, sensor, kinematics, metrics, episode, report and
# configuration tests, and moving obstacles and their world generator (label unit, a few
# seconds in all).
fuzzynav_add_gtest(NAME test_sim LABEL unit
  SOURCES world_test.cpp geometry_test.cpp sensor_test.cpp kinematics_test.cpp metrics_test.cpp
          episode_test.cpp report_test.cpp mover_test.cpp dynamic_worlds_test.cpp
          mover_episode_test.cpp
  LIBS fuzzynav::sim_episode fuzzynav::sim_report fuzzynav::alloc_counter)
fuzzynav_add_gtest(NAME test_sim_app LABEL unit
  SOURCES sim_config_test.cpp bench_test.cpp
  LIBS fuzzynav::sim_app)
