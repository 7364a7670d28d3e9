# fuzzynav::planner — the planner interface, the paper's fuzzy planner, Khatib's APF, VFH+,
# the shared command mapping, trap escape, the navigator (obstacle memory, subgoal search), and the YAML configuration + factory.
add_library(fuzzynav_planner STATIC
  planner.cpp
  perception.cpp
  command_mapping.cpp
  local_planner.cpp
  trap_escape.cpp
  moving_obstacles.cpp
  obstacle_memory.cpp
  subgoal_search.cpp
  navigator.cpp
  apf_planner.cpp
  fuzzy_planner.cpp
  vfh_planner.cpp
  planner_config.cpp
  planner_factory.cpp)
add_library(fuzzynav::planner ALIAS fuzzynav_planner)
target_include_directories(fuzzynav_planner PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_planner
  PUBLIC fuzzynav::params fuzzynav::geometry fuzzynav::fuzzy yaml-cpp
  PRIVATE fuzzynav::options)
