# idl/: the wire types. Generated at build time (fastddsgen for Fast DDS, idlc for Cyclone).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds.cmake)  # guarded by FUZZYNAV_WITH_CYCLONEDDS inside
