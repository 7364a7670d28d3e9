# Record/replay end to end (issue 20): fuzzynav-sim run --record and fuzzynav-replay as
# processes (label replay; the unit tests are tests/unit/planner_cycle_test.cpp).
add_test(NAME replay_e2e
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_e2e.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/replay_e2e $<TARGET_FILE:fuzzynav-sim>
          $<TARGET_FILE:fuzzynav-replay>)
set_tests_properties(replay_e2e PROPERTIES LABELS replay TIMEOUT 300)
