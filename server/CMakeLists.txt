# server/: fuzzynavd — configuration, control loop, transport backends, lifecycle, fuzzynav-ctl.
foreach(part realtime transport fastdds cyclonedds config control lifecycle app ctl viz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
