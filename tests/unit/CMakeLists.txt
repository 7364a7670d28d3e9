# Unit tests of libraries without a test folder of their own (label unit).
# The MCAP writer (server/record, issue 20); its test reads the files back with zlib's CRC-32
# and libzstd's decompressor.
pkg_check_modules(ZSTD_TEST REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
fuzzynav_add_gtest(NAME test_mcap_writer LABEL unit
  SOURCES mcap_writer_test.cpp
  LIBS fuzzynav::record PkgConfig::ZSTD_TEST ZLIB::ZLIB)
# Record/replay of planner cycles (issue 20): PlannerCycle round trips, the MCAP reader, the
# Metadata record, the replay's divergence report.
fuzzynav_add_gtest(NAME test_planner_cycle LABEL unit
  SOURCES planner_cycle_test.cpp
  LIBS fuzzynav::replay fuzzynav::record_cycles)
# fuzzynavd's recording path (issue 20): the control thread -> writer ring, cycle frames, the
# Recorder's rotation, disk cap and filter (also under TSan: the ring's two threads).
fuzzynav_add_gtest(NAME test_recorder LABEL unit
  SOURCES recorder_test.cpp
  LIBS fuzzynav::recorder)
