# sim_client/: fuzzynav-sim — worlds, sonar model, kinematics, episodes, metrics, links.
foreach(part world sensor robot episode report link app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
