# sim_client/link: the episode loop's side of the planner link (in-process, and DDS when built
# with middleware; dds_link.{hpp,cpp} belong to the daemon work).
add_library(fuzzynav_sim_link STATIC inproc_link.cpp recording_link.cpp)
add_library(fuzzynav::sim_link ALIAS fuzzynav_sim_link)
target_include_directories(fuzzynav_sim_link PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_sim_link PUBLIC fuzzynav::planner
  PRIVATE fuzzynav::record_cycles fuzzynav::options)
if(FUZZYNAV_WITH_MIDDLEWARE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds_link.cpp)
  target_sources(fuzzynav_sim_link PRIVATE dds_link.cpp)
  target_link_libraries(fuzzynav_sim_link PUBLIC fuzzynav::transport)
else()
  target_sources(fuzzynav_sim_link PRIVATE dds_link_unavailable.cpp)
endif()
