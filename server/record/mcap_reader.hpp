#pragma once
// A small MCAP reader (https://mcap.dev/spec, major version 0) for fuzzynav-replay and the
// tests: reads a whole file into memory and walks its data section record by record, Schema,
// Channel, Metadata and Message records (inside zstd or uncompressed Chunks too, each chunk's
// CRC-32 checked when set), up to DataEnd. The summary is not needed and not read.
//
// A file cut at a record boundary (a SIGKILLed writer: no DataEnd, no footer) gives what it
// holds, with `complete` false. Anything else that does not follow the specification (bad
// magic, a record cut in the middle, a bad CRC, a chunk that does not decompress, a message
// on an unknown channel) throws McapReadError with what and where.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace fuzzynav::record {

class McapReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapSchemaInfo {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannelInfo {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

struct McapMetadataRecord {
  std::string name;
  std::map<std::string, std::string> values;
};

struct McapContents {
  std::string profile, library;
  std::map<std::uint16_t, McapSchemaInfo> schemas;
  std::map<std::uint16_t, McapChannelInfo> channels;
  std::vector<McapMetadataRecord> metadata;
  std::vector<McapMessage> messages;  // in file order
  std::uint32_t chunks = 0;
  bool complete = false;  // DataEnd was reached (false: the file ends early at a record boundary)
  // The channel id of `topic`, 0 when there is none.
  [[nodiscard]] std::uint16_t channel_id(const std::string& topic) const;
  // The first Metadata record named `name`, nullptr when there is none.
  [[nodiscard]] const McapMetadataRecord* find_metadata(const std::string& name) const;
};

// Parses an MCAP file held in memory. Throws McapReadError("what (at offset N)").
McapContents parse_mcap(const std::vector<std::uint8_t>& file);

// Reads and parses a file. Throws McapReadError (also when it cannot be read).
McapContents read_mcap(const std::string& path);

}  // namespace fuzzynav::record
