// The MCAP reader: records as the specification lays them out (<opcode u8><length u64 LE>
// <content>; strings and byte arrays with a u32 length, maps with a u32 byte length).
#include "server/record/mcap_reader.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <string_view>
#include <system_error>

#include "server/record/mcap_records.hpp"

namespace fuzzynav::record {
namespace {

constexpr std::size_t kRecordPrefix = 9;  // opcode u8 + length u64

// A bounded cursor over one record's content; every read checks the bounds.
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> bytes, std::uint64_t base, const char* what)
      : bytes_(bytes), base_(base), what_(what) {}

  template <typename T>
  T get() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      v = static_cast<T>(v | static_cast<T>(static_cast<T>(bytes_[pos_ + i]) << (8 * i)));
    }
    pos_ += sizeof(T);
    return v;
  }

  std::string string() {
    const auto n = get<std::uint32_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }

  std::map<std::string, std::string> map() {
    const auto n = get<std::uint32_t>();
    need(n);
    Cursor inner(bytes_.subspan(pos_, n), base_ + pos_, what_);
    pos_ += n;
    std::map<std::string, std::string> m;
    while (!inner.done()) {
      std::string key = inner.string();
      m[std::move(key)] = inner.string();
    }
    return m;
  }

  std::span<const std::uint8_t> bytes(std::uint64_t n) {
    need(n);
    auto s = bytes_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }

  std::span<const std::uint8_t> rest() { return bytes(bytes_.size() - pos_); }
  [[nodiscard]] bool done() const { return pos_ == bytes_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - pos_) {
      throw McapReadError(std::string(what_) + " record is shorter than its fields (at offset " +
                          std::to_string(base_ + pos_) + ")");
    }
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  std::uint64_t base_;
  const char* what_;
};

std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
  auto crc = static_cast<std::uint32_t>(::crc32(0, nullptr, 0));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(bytes.size() - done, 1U << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, bytes.data() + done, n));
    done += n;
  }
  return crc;
}

using namespace mcap;  // NOLINT(google-build-using-namespace): the opcodes

class Parser {
 public:
  explicit Parser(McapContents& out) : out_(out) {}

  // Walks the records of `bytes` (the file after its magic, or a chunk's records). Returns
  // false when the walk ended at DataEnd or Footer.
  bool walk(std::span<const std::uint8_t> bytes, std::uint64_t base, bool in_chunk) {
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      const std::uint64_t at = base + pos;
      if (bytes.size() - pos < kRecordPrefix) {
        throw McapReadError("truncated inside a record header (at offset " + std::to_string(at) +
                            ")");
      }
      const std::uint8_t op = bytes[pos];
      std::uint64_t length = 0;
      for (std::size_t i = 0; i < 8; ++i) {
        length |= static_cast<std::uint64_t>(bytes[pos + 1 + i]) << (8 * i);
      }
      if (length > bytes.size() - pos - kRecordPrefix) {
        throw McapReadError(std::string(in_chunk ? "a chunk's record" : "a record") +
                            " (opcode 0x" + hex(op) + ", " + std::to_string(length) +
                            " bytes) runs past the end: truncated (at offset " +
                            std::to_string(at) + ")");
      }
      const auto content = bytes.subspan(pos + kRecordPrefix, static_cast<std::size_t>(length));
      pos += kRecordPrefix + static_cast<std::size_t>(length);
      if (!record(op, content, at + kRecordPrefix, in_chunk)) {
        return false;
      }
    }
    return true;
  }

 private:
  static std::string hex(std::uint8_t v) {
    constexpr std::string_view kDigits = "0123456789abcdef";
    return {kDigits[v >> 4], kDigits[v & 0xF]};
  }

  bool record(std::uint8_t op, std::span<const std::uint8_t> content, std::uint64_t at,
              bool in_chunk) {
    switch (op) {
      case kHeader: {
        Cursor c(content, at, "Header");
        out_.profile = c.string();
        out_.library = c.string();
        return true;
      }
      case kSchema: {
        Cursor c(content, at, "Schema");
        McapSchemaInfo s;
        s.id = c.get<std::uint16_t>();
        s.name = c.string();
        s.encoding = c.string();
        s.data = c.string();
        if (s.id == 0) {
          throw McapReadError("Schema record with id 0 (at offset " + std::to_string(at) + ")");
        }
        out_.schemas[s.id] = std::move(s);
        return true;
      }
      case kChannel: {
        Cursor c(content, at, "Channel");
        McapChannelInfo ch;
        ch.id = c.get<std::uint16_t>();
        ch.schema_id = c.get<std::uint16_t>();
        ch.topic = c.string();
        ch.message_encoding = c.string();
        ch.metadata = c.map();
        if (ch.schema_id != 0 && out_.schemas.count(ch.schema_id) == 0) {
          throw McapReadError("channel " + ch.topic + " names schema " +
                              std::to_string(ch.schema_id) + ", not seen before it (at offset " +
                              std::to_string(at) + ")");
        }
        out_.channels[ch.id] = std::move(ch);
        return true;
      }
      case kMessage: {
        Cursor c(content, at, "Message");
        McapMessage m;
        m.channel_id = c.get<std::uint16_t>();
        m.sequence = c.get<std::uint32_t>();
        m.log_time_ns = c.get<std::uint64_t>();
        m.publish_time_ns = c.get<std::uint64_t>();
        const auto data = c.rest();
        m.data.assign(data.begin(), data.end());
        if (out_.channels.count(m.channel_id) == 0) {
          throw McapReadError("message on unknown channel " + std::to_string(m.channel_id) +
                              " (at offset " + std::to_string(at) + ")");
        }
        out_.messages.push_back(std::move(m));
        return true;
      }
      case kChunk:
        if (in_chunk) {
          throw McapReadError("a chunk inside a chunk (at offset " + std::to_string(at) + ")");
        }
        chunk(content, at);
        return true;
      case kMetadata: {
        Cursor c(content, at, "Metadata");
        McapMetadataRecord m;
        m.name = c.string();
        m.values = c.map();
        out_.metadata.push_back(std::move(m));
        return true;
      }
      case kDataEnd:
        if (!in_chunk) {
          Cursor c(content, at, "DataEnd");
          data_end_offset_ = at - kRecordPrefix;
          data_crc_ = c.get<std::uint32_t>();
        }
        [[fallthrough]];
      case kFooter:
        if (in_chunk) {
          throw McapReadError("DataEnd or Footer inside a chunk (at offset " + std::to_string(at) +
                              ")");
        }
        out_.complete = true;
        return false;
      default:  // message indexes, attachments and whatever a later version adds
        return true;
    }
  }

  void chunk(std::span<const std::uint8_t> content, std::uint64_t at) {
    Cursor c(content, at, "Chunk");
    c.get<std::uint64_t>();  // message start time
    c.get<std::uint64_t>();  // message end time
    const auto uncompressed_size = c.get<std::uint64_t>();
    const auto crc = c.get<std::uint32_t>();
    const std::string compression = c.string();
    const auto records_size = c.get<std::uint64_t>();
    const auto records = c.bytes(records_size);
    const std::string where = " (chunk at offset " + std::to_string(at - kRecordPrefix) + ")";
    if (uncompressed_size > (std::uint64_t{1} << 32)) {
      throw McapReadError("chunk claims " + std::to_string(uncompressed_size) +
                          " uncompressed bytes" + where);
    }
    std::span<const std::uint8_t> plain = records;
    if (compression == "zstd") {
      buffer_.resize(static_cast<std::size_t>(uncompressed_size));
      const std::size_t n =
          ZSTD_decompress(buffer_.data(), buffer_.size(), records.data(), records.size());
      if (ZSTD_isError(n) != 0) {
        throw McapReadError(std::string("zstd chunk does not decompress: ") + ZSTD_getErrorName(n) +
                            where);
      }
      if (n != uncompressed_size) {
        throw McapReadError("zstd chunk decompresses to " + std::to_string(n) + " bytes, not " +
                            std::to_string(uncompressed_size) + where);
      }
      plain = buffer_;
    } else if (!compression.empty()) {
      throw McapReadError("chunk compression '" + compression + "' is not supported" + where);
    } else if (records.size() != uncompressed_size) {
      throw McapReadError("uncompressed chunk of " + std::to_string(records.size()) +
                          " bytes claims " + std::to_string(uncompressed_size) + where);
    }
    if (crc != 0) {
      if (crc32_of(plain) != crc) {
        throw McapReadError("chunk CRC mismatch" + where);
      }
    }
    // The chunk's records are parsed from a copy: buffer_ is reused by the next chunk.
    const std::vector<std::uint8_t> copy(plain.begin(), plain.end());
    walk(copy, 0, true);
    ++out_.chunks;
  }

  McapContents& out_;
  std::vector<std::uint8_t> buffer_;

 public:
  std::uint64_t data_end_offset_ = 0;  // where DataEnd starts; 0: not seen
  std::uint32_t data_crc_ = 0;         // its data section CRC (0: not computed)
};

}  // namespace

std::uint16_t McapContents::channel_id(const std::string& topic) const {
  for (const auto& [id, ch] : channels) {
    if (ch.topic == topic) {
      return id;
    }
  }
  return 0;
}

const McapMetadataRecord* McapContents::find_metadata(const std::string& name) const {
  const auto it =
      std::find_if(metadata.begin(), metadata.end(), [&](const auto& m) { return m.name == name; });
  return it == metadata.end() ? nullptr : &*it;
}

McapContents parse_mcap(const std::vector<std::uint8_t>& file) {
  if (file.size() < kMagic.size() || !std::equal(kMagic.begin(), kMagic.end(), file.begin())) {
    throw McapReadError("not an MCAP file (no MCAP magic at the start)");
  }
  McapContents out;
  Parser parser(out);
  const std::span<const std::uint8_t> body(file.data() + kMagic.size(),
                                           file.size() - kMagic.size());
  parser.walk(body, kMagic.size(), false);
  if (parser.data_end_offset_ != 0 && parser.data_crc_ != 0 &&
      crc32_of(std::span(file.data(), static_cast<std::size_t>(parser.data_end_offset_))) !=
          parser.data_crc_) {
    throw McapReadError("data section CRC mismatch (DataEnd at offset " +
                        std::to_string(parser.data_end_offset_) + ")");
  }
  return out;
}

McapContents read_mcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw McapReadError("cannot open: " + std::generic_category().message(errno));
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) {
    throw McapReadError("cannot read: " + std::generic_category().message(errno));
  }
  return parse_mcap(bytes);
}

}  // namespace fuzzynav::record
