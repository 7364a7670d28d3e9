# sim_client/app: sim.yaml loading, the parallel bench, and the fuzzynav-sim executable.
add_library(fuzzynav_sim_app STATIC sim_config.cpp bench.cpp)
add_library(fuzzynav::sim_app ALIAS fuzzynav_sim_app)
target_include_directories(fuzzynav_sim_app PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_compile_definitions(fuzzynav_sim_app PRIVATE FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzzynav_sim_app
  PUBLIC fuzzynav::sim_episode fuzzynav::sim_report fuzzynav::planner fuzzynav::params
         Threads::Threads
  PRIVATE fuzzynav::options)

add_executable(fuzzynav-sim main.cpp)
target_link_libraries(fuzzynav-sim PRIVATE fuzzynav::sim_app CLI11::CLI11 fuzzynav::options)
install(TARGETS fuzzynav-sim RUNTIME DESTINATION bin)
