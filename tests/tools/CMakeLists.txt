# Test tools: built with the tests, not installed.
# fuzzynav-mcap-sample: MCAP files (ros2 profile) for the independent readers of tests/mcap_readers.
add_executable(fuzzynav-mcap-sample mcap_sample.cpp)
target_link_libraries(fuzzynav-mcap-sample PRIVATE fuzzynav::record CLI11::CLI11 fuzzynav::options)
