# Unit tests of fuzzynavd (label unit): mailboxes, histograms, staleness, validation, config.
if(NOT FUZZYNAV_WITH_MIDDLEWARE)
  return()
endif()
fuzzynav_add_gtest(NAME test_server_mailbox LABEL unit
  SOURCES mailbox_test.cpp
  LIBS fuzzynav::transport fuzzynav::alloc_counter)
