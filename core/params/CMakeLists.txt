# fuzzynav::params — parameter schema (key, unit, bounds, default, doc) and YAML loading that
# refuses bad values with FILE:LINE: key: what. Shared by the planner and the daemon config.
add_library(fuzzynav_params STATIC schema.cpp yaml_loader.cpp)
add_library(fuzzynav::params ALIAS fuzzynav_params)
target_include_directories(fuzzynav_params PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_params PUBLIC yaml-cpp PRIVATE fuzzynav::options)
