# Record/replay end to end (issue 20): fuzzynav-sim run --record and fuzzynav-replay as
# processes (label replay; the unit tests are tests/unit/planner_cycle_test.cpp).
add_test(NAME replay_e2e
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_e2e.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/replay_e2e $<TARGET_FILE:fuzzynav-sim>
          $<TARGET_FILE:fuzzynav-replay>)
set_tests_properties(replay_e2e PROPERTIES LABELS replay TIMEOUT 300)

# fuzzynavd's record: section end to end (issue 20): two daemons (Fast DDS, Cyclone DDS) and
# fuzzynav-sim over DDS on loopback, a reload, a SIGKILL, fuzzynav-replay over the files. Its
# files are read by the independent readers of tests/mcap_readers (fixture).
if(FUZZYNAV_WITH_MIDDLEWARE)
  add_test(NAME daemon_record_e2e
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon_record_e2e.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/daemon_record_e2e $<TARGET_FILE:fuzzynavd>
            $<TARGET_FILE:fuzzynav-sim> $<TARGET_FILE:fuzzynav-replay> $<TARGET_FILE:fuzzynav-ctl>)
  set_tests_properties(daemon_record_e2e PROPERTIES LABELS replay TIMEOUT 400
    FIXTURES_SETUP mcap_daemon_recording)
endif()
