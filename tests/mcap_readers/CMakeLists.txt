# The MCAP files of fuzzynav's writer (server/record, issue 20) read by independent readers:
# @mcap/core's indexed and streaming readers and @foxglove/rosmsg2-serialization (Node.js >= 20,
# versions pinned by package-lock.json), over files written by fuzzynav-mcap-sample: zstd,
# uncompressed, and SIGKILLed mid-stream. Label readers (the release stage of deploy/test.sh
# runs every label but system).
add_test(NAME mcap_readers
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_readers.sh ${CMAKE_CURRENT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/node $<TARGET_FILE:fuzzynav-mcap-sample>)
set_tests_properties(mcap_readers PROPERTIES LABELS readers TIMEOUT 300)
