# fuzzynav-viz checked end to end by clients nobody here wrote (issue 21): a simulated episode
# over DDS (fuzzynavd + fuzzynav-sim), fuzzynav-viz on another vendor when both are built, the
# Foxglove WebSocket client of @foxglove/ws-protocol and the built-in page in Debian's Chromium
# (puppeteer-core), versions pinned by package-lock.json. The asan preset runs it too (label
# integration): the daemon and fuzzynav-viz under ASan+UBSan. DDS domain 193.
if(NOT FUZZYNAV_WITH_MIDDLEWARE OR NOT TARGET fuzzynavd OR NOT TARGET fuzzynav-viz
   OR NOT TARGET fuzzynav-sim)
  return()
endif()
fuzzynav_built_backends(_backends)
add_test(NAME viz_live
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viz_live_e2e.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work ${_backends})
set_tests_properties(viz_live PROPERTIES LABELS integration TIMEOUT 300)
