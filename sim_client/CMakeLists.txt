# sim_client/: fuzzynav-sim — worlds, sonar model, kinematics, episodes, metrics, links.
foreach(part world sensor robot episode report link app replay)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# fuzzynav::sim — the whole simulation library (everything but the executable's main).
add_library(fuzzynav_sim INTERFACE)
add_library(fuzzynav::sim ALIAS fuzzynav_sim)
target_link_libraries(fuzzynav_sim INTERFACE fuzzynav::sim_app)
