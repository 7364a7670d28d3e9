# fuzzynav::record — the MCAP file-format layer of issue 20: an MCAP writer (chunked, zstd,
# summary and indexes), a plain-CDR serializer and ROS 2 message types with their ros2msg
# schemas. No middleware: fuzzynavd and fuzzynav-sim both link it, so the top-level
# CMakeLists.txt adds this folder in every build (FUZZYNAV_WITH_MIDDLEWARE ON or OFF).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

add_library(fuzzynav_record STATIC mcap_writer.cpp ros2_schemas.cpp)
add_library(fuzzynav::record ALIAS fuzzynav_record)
target_include_directories(fuzzynav_record PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_record PRIVATE PkgConfig::ZSTD ZLIB::ZLIB fuzzynav::options)
set_target_properties(fuzzynav_record PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Record/replay of planner cycles (issue 20): the MCAP reader, fuzzynav_msgs/msg/PlannerCycle
# and the recorded planner configuration; fuzzynav-sim --record and fuzzynav-replay link it.
add_library(fuzzynav_record_cycles STATIC mcap_reader.cpp planner_cycle.cpp recorded_config.cpp)
add_library(fuzzynav::record_cycles ALIAS fuzzynav_record_cycles)
target_include_directories(fuzzynav_record_cycles PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_record_cycles
  PUBLIC fuzzynav::record fuzzynav::planner
  PRIVATE PkgConfig::ZSTD ZLIB::ZLIB fuzzynav::options)

# fuzzynavd's recorder (issue 20): the control thread's frames (byte_ring.hpp, cycle_frame.hpp)
# written by a writer thread to rotating MCAP files under a disk cap.
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
add_library(fuzzynav_recorder STATIC recorder.cpp)
add_library(fuzzynav::recorder ALIAS fuzzynav_recorder)
target_include_directories(fuzzynav_recorder PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_recorder
  PUBLIC fuzzynav::record_cycles Threads::Threads
  PRIVATE spdlog::spdlog fuzzynav::options)
