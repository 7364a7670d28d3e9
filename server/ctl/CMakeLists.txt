add_executable(fuzzynav-ctl main.cpp)
target_link_libraries(fuzzynav-ctl PRIVATE fuzzynav::transport CLI11::CLI11 fuzzynav::options)
