fuzzynav_add_gtest(NAME test_planner_params LABEL unit
  SOURCES params_test.cpp planner_config_test.cpp
  LIBS fuzzynav::params fuzzynav::planner)
fuzzynav_add_gtest(NAME test_planner LABEL unit
  SOURCES planner_behaviour_test.cpp
  LIBS fuzzynav::planner)
