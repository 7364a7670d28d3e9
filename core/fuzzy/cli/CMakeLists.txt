add_executable(fuzzynav-fis fuzzynav_fis.cpp)
target_link_libraries(fuzzynav-fis PRIVATE fuzzynav::fuzzy CLI11::CLI11 fuzzynav::options)
