#pragma once
// fuzzynavd's recorder (issue 20, the record: section): the control thread hands one CycleFrame
// per recorded robot cycle to ring() and never waits (a full ring refuses the frame; the loop
// counts the drop in the robot's status); a writer thread turns the frames into
// fuzzynav_msgs/msg/PlannerCycle messages in MCAP files (planner_cycle.hpp) under `directory`:
//   - a new file when the current one reaches max_file_bytes or max_file_age, or when the
//     loop runs a new configuration (each file holds the planner configuration it ran, and
//     the generation changes at a swap);
//   - before a file is opened, the oldest recordings (PREFIX-*.mcap in the folder) are deleted
//     while the folder's recordings and the new file's maximum would exceed max_total_bytes;
//   - the chunk being filled is written at least every flush_period (what a SIGKILL loses);
//   - a write error (disk full) closes the file, logs it, counts the cycles lost and tries a
//     new file after a second.
// The writer thread ("fuzzynav-rec") runs SCHED_OTHER even in a SCHED_FIFO process.
// Files are named PREFIX-YYYYmmddTHHMMSS.mmmZ-NNNN.mcap (UTC, the rotation index), so that the
// name order is the time order; each carries a Metadata record fuzzynav/recording with its
// index, the previous file's name and the configuration generation.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "server/record/byte_ring.hpp"
#include "server/record/mcap_writer.hpp"
#include "server/record/recorded_config.hpp"
#include "server/record/recorder_options.hpp"

namespace fuzzynav::record {

inline constexpr std::string_view kRecordingMetadataName = "fuzzynav/recording";

struct RecorderStats {
  std::uint64_t cycles_written = 0;
  std::uint64_t cycles_lost = 0;  // taken from the ring but not written (I/O errors)
  std::uint64_t files_opened = 0;
  std::uint64_t files_deleted = 0;  // by the disk cap
  std::uint64_t write_errors = 0;
  std::uint64_t bytes_written = 0;  // on disk, every file of this run
  std::string current_file;         // empty: none open
  std::string last_error;
};

class Recorder {
 public:
  // Creates the folder when missing, sizes the ring and starts the writer thread. Throws
  // std::runtime_error ("DIR: what") when the folder cannot be made or written.
  Recorder(RecorderOptions options, ConfigMetadata initial_config);
  ~Recorder();  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Control thread: frames in (push_cycle, cycle_frame.hpp).
  [[nodiscard]] ByteRing& ring() noexcept { return ring_; }
  // Whether robot `id` is recorded (the robots filter). Real-time safe.
  [[nodiscard]] bool records(std::string_view id) const noexcept;

  // The configuration of generation `generation` (the loop's count of swaps), given before it
  // is offered to the loop, so that the writer has it when its first frame arrives.
  void set_config(std::uint32_t generation, ConfigMetadata config);
  // Writes what is queued, closes the file and joins the writer. Idempotent.
  void stop();

  [[nodiscard]] RecorderStats stats() const;
  [[nodiscard]] const RecorderOptions& options() const noexcept { return options_; }

 private:
  struct File;
  void run() noexcept;
  void write_frame(std::span<const std::uint8_t> frame);
  void open_file(std::uint32_t generation, std::int64_t now_ns);
  void close_file() noexcept;
  void enforce_cap();
  void fail(const std::string& what);

  RecorderOptions options_;
  ByteRing ring_;
  mutable std::mutex mutex_;  // configs_ and stats_ (never taken by the control thread)
  std::map<std::uint32_t, ConfigMetadata> configs_;
  RecorderStats stats_;
  std::condition_variable wake_;
  std::atomic<bool> stop_{false};
  // Writer thread's own.
  std::unique_ptr<File> file_;
  std::uint64_t bytes_closed_ = 0;  // bytes of the files already closed
  std::uint32_t file_index_ = 0;
  std::string previous_file_;
  std::int64_t retry_after_ns_ = 0;
  std::thread writer_;
};

}  // namespace fuzzynav::record
