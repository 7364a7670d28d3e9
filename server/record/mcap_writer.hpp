#pragma once
// A small MCAP writer (https://mcap.dev/spec, major version 0), written from the public
// specification for issue 20: the ros2 profile's files (cdr messages, ros2msg schemas),
// chunked and zstd-compressed, with message indexes after each chunk and a summary (schemas,
// channels, statistics, chunk indexes, summary offsets) at close.
//
// Crash safety: Schema and Channel records go to the data section (outside chunks) as soon as
// they are added, so they precede every chunk that uses them; each chunk, followed by its
// message indexes, goes to the file with write(2) as soon as it is complete. A process killed
// at any point leaves a file whose every complete chunk a streaming reader can read (only the
// messages of the chunk being filled are lost; flush() bounds that).
//
// Not thread-safe: one writer thread owns a McapWriter. Errors (bad path, disk full, misuse)
// throw: McapError for I/O, with the path and the errno text; std::invalid_argument or
// std::logic_error for misuse. After an I/O error the writer is closed (the file is left as
// it is, readable up to its last complete chunk).
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fuzzynav::record {

enum class McapCompression { none, zstd };

struct McapOptions {
  std::string profile = "ros2";
  std::string library = "fuzzynav";
  McapCompression compression = McapCompression::zstd;
  int zstd_level = 3;
  // A chunk is closed and written once its uncompressed records reach this size.
  std::size_t chunk_size = std::size_t{1024} * 1024;
};

// An I/O failure: what failed, on which path, with errno's text (strerror).
class McapError : public std::runtime_error {
 public:
  McapError(const std::string& what, const std::string& path, int error_number);
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] int error_number() const { return errno_; }

 private:
  std::string path_;
  int errno_;
};

struct McapStatistics {
  std::uint64_t message_count = 0;     // accepted by write()
  std::uint64_t messages_on_disk = 0;  // in chunks already written
  std::uint32_t chunk_count = 0;       // chunks already written
  std::uint64_t bytes_on_disk = 0;     // file size so far
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
};

class McapWriter {
 public:
  using Metadata = std::map<std::string, std::string>;

  McapWriter();
  ~McapWriter();  // closes (summary and footer) if still open; never throws
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  McapWriter(McapWriter&&) noexcept;
  McapWriter& operator=(McapWriter&&) noexcept;

  // Creates (truncates) the file and writes the magic and the Header record.
  void open(const std::string& path, const McapOptions& options = {});
  // Schema ids start at 1 (0 means "no schema" in a Channel).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // schema_id 0 or one returned by add_schema. Channel ids start at 1.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const Metadata& metadata = {});
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);
  // A Metadata record (name and string pairs), written to the data section at once (outside
  // any chunk) and listed by a Metadata Index in the summary.
  void add_metadata(std::string_view name, const Metadata& metadata);
  // Ends the chunk being filled now (if any) and writes it: what was written so far survives
  // a crash.
  void flush();
  // Writes the last chunk, DataEnd, the summary, the summary offsets, the footer and the
  // closing magic, then closes the file. A second call does nothing.
  void close();

  [[nodiscard]] bool is_open() const;
  [[nodiscard]] const std::string& path() const;
  [[nodiscard]] McapStatistics statistics() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace fuzzynav::record
