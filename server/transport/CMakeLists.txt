# fuzzynav::transport_core — the backend-neutral participant: inbox and outbox ports, endpoint
#                            plan, the dds: config section (backends link it).
# fuzzynav::transport      — transport_core + make_transport() over every backend that is built.
add_library(fuzzynav_transport_core STATIC
  topics.cpp robot_share.cpp inbox.cpp outbox.cpp hop_trace.cpp endpoint_plan.cpp transport.cpp ros2/ros2_profile.cpp
  config_search.cpp transport_config.cpp)
target_compile_definitions(fuzzynav_transport_core PRIVATE
  FUZZYNAV_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_library(fuzzynav::transport_core ALIAS fuzzynav_transport_core)
target_include_directories(fuzzynav_transport_core PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_transport_core PUBLIC fuzzynav::realtime fuzzynav::params Threads::Threads PRIVATE fuzzynav::options)
set_target_properties(fuzzynav_transport_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Backend targets are defined in sibling folders processed after this one: generator
# expressions resolve them once the whole tree is configured. A backend names its library
# fuzzynav_transport_<name> and defines make_<name>_transport() (backends.hpp).
add_library(fuzzynav_transport STATIC transport_factory.cpp)
add_library(fuzzynav::transport ALIAS fuzzynav_transport)
set(_fast fuzzynav_transport_fastdds)
set(_cyclone fuzzynav_transport_cyclonedds)
target_link_libraries(fuzzynav_transport
  PUBLIC fuzzynav::transport_core $<TARGET_NAME_IF_EXISTS:${_fast}> $<TARGET_NAME_IF_EXISTS:${_cyclone}>
  PRIVATE fuzzynav::options)
target_compile_definitions(fuzzynav_transport PRIVATE
  $<$<TARGET_EXISTS:${_fast}>:FUZZYNAV_HAVE_FASTDDS>
  $<$<TARGET_EXISTS:${_cyclone}>:FUZZYNAV_HAVE_CYCLONEDDS>)
