# fuzzynav::realtime — the primitives between real-time and other threads: latest value and
# its table, SPSC queue, fixed string, doorbell, robot directory (IdIndex), counters.
add_library(fuzzynav_realtime STATIC doorbell.cpp)
add_library(fuzzynav::realtime ALIAS fuzzynav_realtime)
target_include_directories(fuzzynav_realtime PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_realtime PUBLIC Threads::Threads PRIVATE fuzzynav::options)
set_target_properties(fuzzynav_realtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
