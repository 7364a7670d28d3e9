# fuzzynav::geometry — angles and frames on Eigen (header-only).
add_library(fuzzynav_geometry INTERFACE)
add_library(fuzzynav::geometry ALIAS fuzzynav_geometry)
target_include_directories(fuzzynav_geometry INTERFACE ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_geometry INTERFACE Eigen3::Eigen)
