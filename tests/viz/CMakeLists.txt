# fuzzynav-viz's Foxglove WebSocket server (issue 21) on loopback. The websocketpp client of the
# tests is built as C++17 in a library of its own (websocketpp 0.8.2 is not valid C++20).
if(NOT TARGET fuzzynav::viz_server)
  return()
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/client.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)

add_library(fuzzynav_viz_test_client STATIC ws_test_client.cpp)
set_target_properties(fuzzynav_viz_test_client PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(fuzzynav_viz_test_client PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_include_directories(fuzzynav_viz_test_client SYSTEM PRIVATE
  ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(fuzzynav_viz_test_client PRIVATE ASIO_STANDALONE)
# As for server/viz/ws_core.cpp: asio inlined trips GCC 12's -Wnull-dereference, and under
# ThreadSanitizer its fences -Wtsan.
set(_client_options -Wno-null-dereference)
if(FUZZYNAV_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND _client_options -Wno-tsan)
endif()
set_source_files_properties(ws_test_client.cpp PROPERTIES COMPILE_OPTIONS "${_client_options}")
target_link_libraries(fuzzynav_viz_test_client PUBLIC Threads::Threads PRIVATE fuzzynav::options)

fuzzynav_add_gtest(NAME test_viz_server LABEL unit
  SOURCES foxglove_server_test.cpp
  LIBS fuzzynav::viz_server fuzzynav_viz_test_client nlohmann_json::nlohmann_json)
