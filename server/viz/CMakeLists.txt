# fuzzynav::viz_server (issue 21): the Foxglove WebSocket server of fuzzynav-viz and its built-in
# page. websocketpp (Debian 0.8.2, header-only) over standalone asio; nlohmann-json for the
# protocol's JSON. websocketpp 0.8.2 does not parse as C++20 (template-id constructors), so
# ws_core.cpp, the only file that includes it, is built as C++17 in a library of its own.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)

# The page, embedded as byte arrays (no file lookups at run time).
set(_page_files
  ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/page/app.js
  ${CMAKE_CURRENT_SOURCE_DIR}/page/style.css
  ${CMAKE_CURRENT_SOURCE_DIR}/page/favicon.svg)
set(_page_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
add_custom_command(OUTPUT ${_page_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_page_cpp} "-DFILES=${_page_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${_page_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding server/viz/page"
  VERBATIM)

# Generated code: not under fuzzynav::options' warnings.
add_library(fuzzynav_viz_page STATIC ${_page_cpp})
target_include_directories(fuzzynav_viz_page PRIVATE ${FUZZYNAV_INCLUDE_ROOT})
set_target_properties(fuzzynav_viz_page PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(fuzzynav_viz_ws STATIC ws_core.cpp)
set_target_properties(fuzzynav_viz_ws PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(fuzzynav_viz_ws PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_include_directories(fuzzynav_viz_ws SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(fuzzynav_viz_ws PRIVATE ASIO_STANDALONE)
# asio's scheduler, inlined into our code at -O2, trips GCC 12's -Wnull-dereference (a
# flow-analysis warning, which the system-header exemption does not cover). Source options
# come after the target's, so this wins over fuzzynav::options.
# Under ThreadSanitizer GCC also refuses the std::atomic_thread_fence that asio's handlers use
# (-Wtsan: TSan does not model fences); asio's own races, if any, are named in tests/tsan.supp.
set(_ws_core_options -Wno-null-dereference)
if(FUZZYNAV_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND _ws_core_options -Wno-tsan)
endif()
set_source_files_properties(ws_core.cpp PROPERTIES COMPILE_OPTIONS "${_ws_core_options}")
target_link_libraries(fuzzynav_viz_ws
  PUBLIC Threads::Threads
  PRIVATE fuzzynav_viz_page nlohmann_json::nlohmann_json spdlog::spdlog fuzzynav::options)

add_library(fuzzynav_viz_server STATIC foxglove_server.cpp)
add_library(fuzzynav::viz_server ALIAS fuzzynav_viz_server)
target_include_directories(fuzzynav_viz_server PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
target_link_libraries(fuzzynav_viz_server PUBLIC fuzzynav_viz_ws PRIVATE fuzzynav::options)
set_target_properties(fuzzynav_viz_server PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The feeder (live_feed.cpp: the viewer's inbox -> channels) and fuzzynav-viz itself, with the
# transport (a DDS viewer participant).
if(TARGET fuzzynav::transport)
  add_library(fuzzynav_viz_feed STATIC live_feed.cpp)
  add_library(fuzzynav::viz_feed ALIAS fuzzynav_viz_feed)
  target_include_directories(fuzzynav_viz_feed PUBLIC ${FUZZYNAV_INCLUDE_ROOT})
  target_link_libraries(fuzzynav_viz_feed
    PUBLIC fuzzynav::viz_server fuzzynav::transport_core fuzzynav::record fuzzynav::planner
    PRIVATE nlohmann_json::nlohmann_json fuzzynav::options)
  add_executable(fuzzynav-viz main.cpp)
  target_link_libraries(fuzzynav-viz PRIVATE fuzzynav::viz_feed fuzzynav::transport CLI11::CLI11
                                             fuzzynav::options)
endif()
