fuzzynav_add_gtest(NAME test_planner_params LABEL unit
  SOURCES params_test.cpp planner_config_test.cpp
  LIBS fuzzynav::params fuzzynav::planner)
fuzzynav_add_gtest(NAME test_planner LABEL unit
  SOURCES planner_behaviour_test.cpp trap_escape_test.cpp command_geometry_test.cpp
    fast_path_test.cpp extreme_input_test.cpp planner_state_test.cpp
  LIBS fuzzynav::planner)
# Its own binary, so that the tsan preset builds only what it runs.
fuzzynav_add_gtest(NAME test_planner_threads LABEL unit
  SOURCES concurrent_step_test.cpp
  LIBS fuzzynav::planner Threads::Threads)
fuzzynav_add_gtest(NAME test_planner_rules LABEL unit
  SOURCES rule_table_test.cpp
  LIBS fuzzynav::planner PkgConfig::FUZZYLITE)
fuzzynav_add_gtest(NAME test_planner_realtime LABEL unit
  SOURCES realtime_test.cpp
  LIBS fuzzynav::planner fuzzynav::alloc_counter)
fuzzynav_add_gtest(NAME test_planner_navigator LABEL unit
  SOURCES navigator_test.cpp moving_obstacles_test.cpp
  LIBS fuzzynav::planner fuzzynav::alloc_counter)
