# The MCAP files of fuzzynav's writer (server/record, issue 20) read by independent readers:
# @mcap/core's indexed and streaming readers and @foxglove/rosmsg2-serialization (Node.js >= 20,
# versions pinned by package-lock.json), over files written by fuzzynav-mcap-sample: zstd,
# uncompressed, and SIGKILLed mid-stream. Label readers (the release stage of deploy/test.sh
# runs every label but system).
# Also a recording of fuzzynav-sim run --record (issue 20), made by the fixture below and read
# by check_recording.mjs.
add_test(NAME mcap_readers_sim_recording
  COMMAND $<TARGET_FILE:fuzzynav-sim> --config ${PROJECT_SOURCE_DIR}/config/sim.yaml run
          --world ${PROJECT_SOURCE_DIR}/config/worlds/open_field.txt
          --record ${CMAKE_CURRENT_BINARY_DIR}/sim_recording.mcap)
set_tests_properties(mcap_readers_sim_recording PROPERTIES LABELS readers TIMEOUT 120
  FIXTURES_SETUP mcap_sim_recording)
# And the files of fuzzynavd's record: section (tests/record/daemon_record_e2e.sh: a daemon
# stopped cleanly, and one SIGKILLed mid-episode).
add_test(NAME mcap_readers
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_readers.sh ${CMAKE_CURRENT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/node $<TARGET_FILE:fuzzynav-mcap-sample>
          ${CMAKE_CURRENT_BINARY_DIR}/sim_recording.mcap
          ${PROJECT_BINARY_DIR}/tests/record/daemon_record_e2e)
set_tests_properties(mcap_readers PROPERTIES LABELS readers TIMEOUT 300
  FIXTURES_REQUIRED "mcap_sim_recording;mcap_daemon_recording")
