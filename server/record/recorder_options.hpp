#pragma once
// The recorder's settings (recorder.hpp), apart so that the daemon's configuration holds them
// without the recorder itself.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "server/record/mcap_writer.hpp"

namespace fuzzynav::record {

// What fuzzynavd's record: section sets (server/config/daemon_config.cpp: keys, units, bounds).
struct RecorderOptions {
  std::string directory;
  std::string file_prefix = "fuzzynavd";
  std::vector<std::string> robots;  // empty: every robot
  std::uint64_t max_file_bytes = std::uint64_t{256} << 20;
  std::int64_t max_file_age_ns = 3'600'000'000'000;
  std::uint64_t max_total_bytes = std::uint64_t{4} << 30;
  std::size_t queue_bytes = std::size_t{16} << 20;
  McapCompression compression = McapCompression::zstd;
  std::size_t chunk_bytes = std::size_t{1} << 20;
  std::int64_t flush_period_ns = 1'000'000'000;
  friend bool operator==(const RecorderOptions&, const RecorderOptions&) = default;
};

}  // namespace fuzzynav::record
