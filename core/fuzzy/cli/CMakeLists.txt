add_executable(fuzzynav-fis fuzzynav_fis.cpp surface_svg.cpp)
target_link_libraries(fuzzynav-fis PRIVATE fuzzynav::fuzzy fuzzynav::util CLI11::CLI11 fuzzynav::options)
