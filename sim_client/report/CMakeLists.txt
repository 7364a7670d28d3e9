# sim_client/report: episode JSON, CSV rows, Markdown summary tables and SVG pictures.
add_library(fuzzynav_sim_report STATIC episode_report.cpp svg.cpp)
add_library(fuzzynav::sim_report ALIAS fuzzynav_sim_report)
target_include_directories(fuzzynav_sim_report PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_sim_report PUBLIC fuzzynav::sim_episode PRIVATE fuzzynav::util fuzzynav::options)
