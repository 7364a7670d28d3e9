add_executable(fuzzynavd main.cpp)
target_link_libraries(fuzzynavd PRIVATE fuzzynav::server_lifecycle CLI11::CLI11 fuzzynav::options)
