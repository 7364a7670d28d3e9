// The MCAP writer (server/record, issue 20), checked by a small reader written here from the
// specification: records parsed one by one, chunk CRCs and zstd decompression, message indexes
// against the chunks they follow, the data section CRC, the summary (its CRC, its offsets, the
// statistics' counts, the chunk indexes). Also: CDR byte layouts against hand-computed bytes,
// files cut after a complete chunk and in the middle of one, a writer SIGKILLed mid-stream,
// and the error paths.
#include "server/record/mcap_writer.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "server/record/cdr_writer.hpp"
#include "server/record/ros2_schemas.hpp"

namespace {

using fuzzynav::record::CdrWriter;
using fuzzynav::record::McapCompression;
using fuzzynav::record::McapError;
using fuzzynav::record::McapOptions;
using fuzzynav::record::McapWriter;
namespace ros2 = fuzzynav::record::ros2;
using Bytes = std::vector<std::uint8_t>;

// --- a reader written from the specification -------------------------------------------------

class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  explicit Cursor(std::span<const std::uint8_t> s) : Cursor(s.data(), s.size()) {}
  [[nodiscard]] std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  template <typename T>
  T get() {
    need(sizeof(T));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      v |= std::uint64_t{p_[i]} << (8 * i);
    }
    p_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::span<const std::uint8_t> take(std::size_t n) {
    need(n);
    std::span<const std::uint8_t> s(p_, n);
    p_ += n;
    return s;
  }
  std::string string() {
    const auto n = get<std::uint32_t>();
    const auto s = take(n);
    return {s.begin(), s.end()};
  }
  // A Map<uint16, uint64> (channel counts, message index offsets).
  std::map<std::uint16_t, std::uint64_t> id_map() {
    Cursor m(take(get<std::uint32_t>()));
    std::map<std::uint16_t, std::uint64_t> out;
    while (m.left() > 0) {
      const auto id = m.get<std::uint16_t>();
      out[id] = m.get<std::uint64_t>();
    }
    return out;
  }
  std::map<std::string, std::string> string_map() {
    Cursor m(take(get<std::uint32_t>()));
    std::map<std::string, std::string> out;
    while (m.left() > 0) {
      auto k = m.string();
      out[k] = m.string();
    }
    return out;
  }

 private:
  void need(std::size_t n) const {
    if (left() < n) {
      throw std::runtime_error("record shorter than its fields");
    }
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

struct Message {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  Bytes data;
  bool operator==(const Message&) const = default;
};

struct ChannelRec {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, encoding;
  std::map<std::string, std::string> metadata;
};

struct SchemaRec {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct ChunkSeen {
  std::uint64_t offset = 0, length = 0, start_time = 0, end_time = 0;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
  std::string compression;
  std::uint64_t message_index_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  bool operator==(const ChunkSeen&) const = default;
};

struct Parsed {
  std::string profile, library;
  std::map<std::uint16_t, SchemaRec> schemas;
  std::map<std::uint16_t, ChannelRec> channels;
  std::map<std::uint16_t, std::uint64_t> channel_offsets, schema_offsets;  // first record
  std::vector<Message> messages;                                           // in file order
  std::vector<ChunkSeen> chunks;
  bool data_end = false;  // DataEnd reached (and its CRC checked)
  bool complete = false;  // footer, summary and closing magic checked
  std::string stopped;    // why the streaming pass stopped early ("" when it did not)
  // From the summary:
  std::uint64_t stat_messages = 0, stat_chunks = 0, stat_start = 0, stat_end = 0;
  std::uint16_t stat_schemas = 0;
  std::uint32_t stat_channels = 0;
  std::map<std::uint16_t, std::uint64_t> stat_channel_counts;
  std::vector<ChunkSeen> chunk_indexes;
  std::set<std::uint8_t> summary_groups;
};

std::uint32_t crc_of(const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(::crc32(0, nullptr, 0), data, static_cast<uInt>(n)));
}

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

// One pass in file order, as a streaming reader goes; the summary is then checked from the
// footer, as an indexed reader goes. Failures inside records are test failures; a file that
// ends inside a record stops the pass (parsed.stopped says where).
Parsed parse_mcap(const Bytes& file) {
  Parsed out;
  EXPECT_GE(file.size(), 8U);
  EXPECT_EQ(0, std::memcmp(file.data(), kMagic, 8)) << "leading magic";
  std::size_t pos = 8;
  constexpr std::size_t kNone = SIZE_MAX;
  std::size_t last_chunk = kNone;  // index in out.chunks of the chunk the indexes follow
  std::map<std::uint64_t, Message> last_chunk_messages;  // by offset in the chunk
  bool first = true;
  while (pos < file.size()) {
    if (file.size() - pos < 9) {
      out.stopped = "record opcode/length cut at " + std::to_string(pos);
      break;
    }
    const std::uint8_t op = file[pos];
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) {
      len |= std::uint64_t{file[pos + 1 + i]} << (8 * i);
    }
    if (len > file.size() - pos - 9) {
      out.stopped = "record " + std::to_string(op) + " cut at " + std::to_string(pos);
      break;
    }
    Cursor c(file.data() + pos + 9, len);
    if (first) {
      EXPECT_EQ(op, 0x01) << "the first record is the Header";
      first = false;
    }
    if (op != 0x07) {
      last_chunk = kNone;
    }
    switch (op) {
      case 0x01:
        out.profile = c.string();
        out.library = c.string();
        break;
      case 0x03: {
        SchemaRec s;
        s.id = c.get<std::uint16_t>();
        s.name = c.string();
        s.encoding = c.string();
        s.data = c.string();
        out.schema_offsets.try_emplace(s.id, pos);
        out.schemas[s.id] = s;
        break;
      }
      case 0x04: {
        ChannelRec ch;
        ch.id = c.get<std::uint16_t>();
        ch.schema_id = c.get<std::uint16_t>();
        ch.topic = c.string();
        ch.encoding = c.string();
        ch.metadata = c.string_map();
        if (ch.schema_id != 0) {
          EXPECT_TRUE(out.schemas.contains(ch.schema_id)) << "channel before its schema";
        }
        out.channel_offsets.try_emplace(ch.id, pos);
        out.channels[ch.id] = ch;
        break;
      }
      case 0x06: {
        ChunkSeen ck;
        ck.offset = pos;
        ck.length = 9 + len;
        ck.start_time = c.get<std::uint64_t>();
        ck.end_time = c.get<std::uint64_t>();
        ck.uncompressed_size = c.get<std::uint64_t>();
        const auto crc = c.get<std::uint32_t>();
        ck.compression = c.string();
        ck.compressed_size = c.get<std::uint64_t>();
        const auto payload = c.take(ck.compressed_size);
        EXPECT_EQ(c.left(), 0U);
        Bytes records;
        if (ck.compression == "zstd") {
          records.assign(ck.uncompressed_size, 0);
          const auto n =
              ZSTD_decompress(records.data(), records.size(), payload.data(), payload.size());
          EXPECT_FALSE(ZSTD_isError(n)) << ZSTD_getErrorName(n);
          EXPECT_EQ(n, ck.uncompressed_size);
        } else {
          EXPECT_EQ(ck.compression, "");
          records.assign(payload.begin(), payload.end());
        }
        EXPECT_EQ(crc, crc_of(records.data(), records.size())) << "chunk CRC";
        last_chunk_messages.clear();
        Cursor in(records);
        std::uint64_t min_t = UINT64_MAX, max_t = 0;
        while (in.left() > 0) {
          const std::size_t at = records.size() - in.left();
          const auto iop = in.get<std::uint8_t>();
          Cursor r(in.take(in.get<std::uint64_t>()));
          EXPECT_EQ(iop, 0x05) << "only messages inside chunks";
          Message m;
          m.channel = r.get<std::uint16_t>();
          m.sequence = r.get<std::uint32_t>();
          m.log_time = r.get<std::uint64_t>();
          m.publish_time = r.get<std::uint64_t>();
          const auto d = r.take(r.left());
          m.data.assign(d.begin(), d.end());
          EXPECT_TRUE(out.channels.contains(m.channel)) << "message before its channel";
          min_t = std::min(min_t, m.log_time);
          max_t = std::max(max_t, m.log_time);
          last_chunk_messages[at] = m;
          out.messages.push_back(m);
        }
        EXPECT_EQ(ck.start_time, min_t);
        EXPECT_EQ(ck.end_time, max_t);
        out.chunks.push_back(ck);
        last_chunk = out.chunks.size() - 1;
        break;
      }
      case 0x07: {
        EXPECT_NE(last_chunk, kNone) << "a message index not after a chunk";
        if (last_chunk == kNone) {
          break;
        }
        auto& ck = out.chunks[last_chunk];
        const auto channel = c.get<std::uint16_t>();
        Cursor entries(c.take(c.get<std::uint32_t>()));
        EXPECT_FALSE(ck.message_index_offsets.contains(channel));
        ck.message_index_offsets[channel] = pos;
        ck.message_index_length += 9 + len;
        std::size_t count = 0;
        while (entries.left() > 0) {
          const auto t = entries.get<std::uint64_t>();
          const auto off = entries.get<std::uint64_t>();
          if (!last_chunk_messages.contains(off)) {
            ADD_FAILURE() << "message index offset " << off << " is no message";
            continue;
          }
          EXPECT_EQ(last_chunk_messages[off].channel, channel);
          EXPECT_EQ(last_chunk_messages[off].log_time, t);
          ++count;
        }
        std::size_t expected = 0;
        for (const auto& [off, m] : last_chunk_messages) {
          expected += m.channel == channel ? 1 : 0;
        }
        EXPECT_EQ(count, expected) << "one entry per message of the channel";
        break;
      }
      case 0x0F: {
        const auto crc = c.get<std::uint32_t>();
        EXPECT_EQ(crc, crc_of(file.data(), pos)) << "data section CRC";
        out.data_end = true;
        break;
      }
      default:
        ADD_FAILURE() << "unexpected record " << int{op} << " in the data section at " << pos;
    }
    pos += 9 + len;
    if (op == 0x0F) {
      break;
    }
  }
  if (!out.data_end) {
    return out;
  }
  // Each chunk has a message index for every channel that has messages in it.
  for (const auto& ck : out.chunks) {
    EXPECT_FALSE(ck.message_index_offsets.empty());
  }

  // --- summary, from the footer -------------------------------------------------------------
  constexpr std::size_t kFooterLen = 9 + 20;
  if (file.size() < pos + kFooterLen + 8) {
    out.stopped = "no footer";
    return out;
  }
  EXPECT_EQ(0, std::memcmp(file.data() + file.size() - 8, kMagic, 8)) << "closing magic";
  const std::size_t footer_at = file.size() - 8 - kFooterLen;
  Cursor f(file.data() + footer_at, kFooterLen);
  EXPECT_EQ(f.get<std::uint8_t>(), 0x02);
  EXPECT_EQ(f.get<std::uint64_t>(), 20U);
  const auto summary_start = f.get<std::uint64_t>();
  const auto summary_offset_start = f.get<std::uint64_t>();
  const auto summary_crc = f.get<std::uint32_t>();
  EXPECT_EQ(summary_start, pos) << "the summary starts right after DataEnd";
  EXPECT_EQ(summary_crc,
            crc_of(file.data() + summary_start, footer_at + 1 + 8 + 16 - summary_start))
      << "summary CRC";
  EXPECT_LT(summary_offset_start, footer_at);

  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups_seen;  // op → range
  std::size_t p = summary_start;
  while (p < summary_offset_start) {
    const std::uint8_t op = file[p];
    Cursor lc(file.data() + p + 1, 8);
    const auto len = lc.get<std::uint64_t>();
    Cursor c(file.data() + p + 9, len);
    auto [it, fresh] = groups_seen.try_emplace(op, p, 0);
    EXPECT_TRUE(fresh || it->second.first + it->second.second == p)
        << "records of one kind are contiguous (op " << int{op} << ")";
    it->second.second += 9 + len;
    switch (op) {
      case 0x03: {
        const auto id = c.get<std::uint16_t>();
        EXPECT_TRUE(out.schemas.contains(id));
        EXPECT_EQ(c.string(), out.schemas[id].name);
        break;
      }
      case 0x04: {
        const auto id = c.get<std::uint16_t>();
        EXPECT_TRUE(out.channels.contains(id));
        c.get<std::uint16_t>();
        EXPECT_EQ(c.string(), out.channels[id].topic);
        break;
      }
      case 0x0B: {
        out.stat_messages = c.get<std::uint64_t>();
        out.stat_schemas = c.get<std::uint16_t>();
        out.stat_channels = c.get<std::uint32_t>();
        EXPECT_EQ(c.get<std::uint32_t>(), 0U);  // attachments
        EXPECT_EQ(c.get<std::uint32_t>(), 0U);  // metadata
        out.stat_chunks = c.get<std::uint32_t>();
        out.stat_start = c.get<std::uint64_t>();
        out.stat_end = c.get<std::uint64_t>();
        out.stat_channel_counts = c.id_map();
        break;
      }
      case 0x08: {
        ChunkSeen ck;
        ck.start_time = c.get<std::uint64_t>();
        ck.end_time = c.get<std::uint64_t>();
        ck.offset = c.get<std::uint64_t>();
        ck.length = c.get<std::uint64_t>();
        ck.message_index_offsets = c.id_map();
        ck.message_index_length = c.get<std::uint64_t>();
        ck.compression = c.string();
        ck.compressed_size = c.get<std::uint64_t>();
        ck.uncompressed_size = c.get<std::uint64_t>();
        out.chunk_indexes.push_back(ck);
        break;
      }
      default:
        ADD_FAILURE() << "unexpected summary record " << int{op};
    }
    p += 9 + len;
  }
  EXPECT_EQ(p, summary_offset_start);
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups_listed;
  while (p < footer_at) {
    EXPECT_EQ(file[p], 0x0E);
    Cursor c(file.data() + p + 1, 8 + 17);
    EXPECT_EQ(c.get<std::uint64_t>(), 17U);
    const auto op = c.get<std::uint8_t>();
    const auto start = c.get<std::uint64_t>();
    groups_listed[op] = {start, c.get<std::uint64_t>()};
    out.summary_groups.insert(op);
    p += 9 + 17;
  }
  EXPECT_EQ(p, footer_at);
  EXPECT_EQ(groups_listed, groups_seen) << "summary offsets locate every group";

  // The chunk indexes describe the chunks and message indexes found in the data section.
  EXPECT_EQ(out.chunk_indexes, out.chunks);
  EXPECT_EQ(out.stat_messages, out.messages.size());
  EXPECT_EQ(out.stat_chunks, out.chunks.size());
  EXPECT_EQ(out.stat_schemas, out.schemas.size());
  EXPECT_EQ(out.stat_channels, out.channels.size());
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t t0 = UINT64_MAX, t1 = 0;
  for (const auto& m : out.messages) {
    ++counts[m.channel];
    t0 = std::min(t0, m.log_time);
    t1 = std::max(t1, m.log_time);
  }
  for (const auto& [id, n] : out.stat_channel_counts) {
    EXPECT_EQ(n, counts[id]) << "channel " << id;
  }
  if (!out.messages.empty()) {
    EXPECT_EQ(out.stat_start, t0);
    EXPECT_EQ(out.stat_end, t1);
  }
  out.complete = !::testing::Test::HasFailure();
  return out;
}

Bytes read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Deterministic payloads of varying length.
Bytes payload(std::uint32_t i, std::uint16_t channel) {
  Bytes b(5 + static_cast<std::size_t>((i * 7 + channel) % 61));
  for (std::size_t k = 0; k < b.size(); ++k) {
    b[k] = static_cast<std::uint8_t>(std::size_t{i} * 31 + k + channel);
  }
  return b;
}

// Writes `n` cycles on three channels (two schemas), returning what was written.
std::vector<Message> write_sample(McapWriter& w, std::uint32_t n) {
  const auto s1 = w.add_schema("pkg/msg/A", "ros2msg", "int32 a\n");
  const auto s2 = w.add_schema("pkg/msg/B", "ros2msg", "float64 b\n");
  const std::uint16_t ch[3] = {w.add_channel(s1, "/a", "cdr", {{"k", "v"}}),
                               w.add_channel(s2, "/b", "cdr"), w.add_channel(s2, "/b2", "cdr")};
  std::vector<Message> written;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (c == 2 && i % 5 != 0) {
        continue;  // a sparse channel: absent from some chunks
      }
      Message m{ch[c], i, 1'000'000'000ULL + i * 10'000'000ULL + c, 1'000'000'000ULL + i, {}};
      m.data = payload(i, ch[c]);
      w.write(m.channel, m.sequence, m.log_time, m.publish_time, m.data);
      written.push_back(m);
    }
  }
  return written;
}

class McapWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("fuzzynav_mcap_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  [[nodiscard]] std::string file(const std::string& name) const { return dir_ / name; }
  // write_sample's cycles in a new file, closed; the writer's statistics in stats_.
  std::vector<Message> write_closed(const std::string& name, std::uint32_t cycles,
                                    const McapOptions& options) {
    McapWriter w;
    w.open(file(name), options);
    auto written = write_sample(w, cycles);
    w.close();
    EXPECT_FALSE(w.is_open());
    stats_ = w.statistics();
    return written;
  }
  fuzzynav::record::McapStatistics stats_;
  std::filesystem::path dir_;
};

TEST_F(McapWriterTest, RoundTripZstdManyChunks) {
  McapOptions o;
  o.chunk_size = 4096;
  const auto written = write_closed("a.mcap", 1000, o);
  const Parsed p = parse_mcap(read_file(file("a.mcap")));
  ASSERT_TRUE(p.complete) << p.stopped;
  EXPECT_EQ(p.profile, "ros2");
  EXPECT_EQ(p.library, "fuzzynav");
  EXPECT_EQ(p.messages, written);
  EXPECT_GT(p.chunks.size(), 10U);
  for (const auto& ck : p.chunks) {
    EXPECT_EQ(ck.compression, "zstd");
    EXPECT_LT(ck.compressed_size, ck.uncompressed_size);
  }
  ASSERT_EQ(p.channels.size(), 3U);
  EXPECT_EQ(p.channels.at(1).metadata, (std::map<std::string, std::string>{{"k", "v"}}));
  EXPECT_EQ(p.channels.at(3).schema_id, 2);
  EXPECT_EQ(p.schemas.at(2).data, "float64 b\n");
  EXPECT_EQ(p.stat_channel_counts.at(3), 200U);
  EXPECT_EQ(p.summary_groups, (std::set<std::uint8_t>{0x03, 0x04, 0x08, 0x0B}));
  const auto& st = stats_;
  EXPECT_EQ(st.message_count, written.size());
  EXPECT_EQ(st.messages_on_disk, written.size());
  EXPECT_EQ(st.chunk_count, p.chunks.size());
  EXPECT_EQ(st.bytes_on_disk, std::filesystem::file_size(file("a.mcap")));
}

TEST_F(McapWriterTest, RoundTripUncompressed) {
  McapOptions o;
  o.compression = McapCompression::none;
  o.chunk_size = 1000;
  o.profile = "x";
  o.library = "lib 1";
  const auto written = write_closed("a.mcap", 300, o);
  const Parsed p = parse_mcap(read_file(file("a.mcap")));
  ASSERT_TRUE(p.complete) << p.stopped;
  EXPECT_EQ(p.profile, "x");
  EXPECT_EQ(p.library, "lib 1");
  EXPECT_EQ(p.messages, written);
  for (const auto& ck : p.chunks) {
    EXPECT_EQ(ck.compression, "");
    EXPECT_EQ(ck.compressed_size, ck.uncompressed_size);
  }
}

TEST_F(McapWriterTest, EmptyFileAndDestructorClose) {
  {
    McapWriter w;
    w.open(file("empty.mcap"));
  }  // the destructor writes the summary
  const Parsed p = parse_mcap(read_file(file("empty.mcap")));
  ASSERT_TRUE(p.complete) << p.stopped;
  EXPECT_TRUE(p.messages.empty());
  EXPECT_EQ(p.stat_messages, 0U);
  EXPECT_EQ(p.summary_groups, (std::set<std::uint8_t>{0x0B}));
}

TEST_F(McapWriterTest, SchemasAndChannelsPrecedeTheirChunksAndFlushEndsAChunk) {
  McapWriter w;
  w.open(file("a.mcap"));
  const auto s = w.add_schema("pkg/msg/A", "ros2msg", "int32 a\n");
  const auto a = w.add_channel(s, "/a", "cdr");
  const Bytes d{1, 2, 3};
  w.write(a, 0, 10, 10, d);
  w.flush();
  EXPECT_EQ(w.statistics().chunk_count, 1U);
  w.flush();  // nothing buffered: no empty chunk
  EXPECT_EQ(w.statistics().chunk_count, 1U);
  const auto b = w.add_channel(s, "/b", "cdr");  // added after a chunk: still before its own
  w.write(b, 0, 20, 20, d);
  w.write(a, 1, 15, 15, d);  // out of order log times: the chunk's range covers both
  w.close();
  const Parsed p = parse_mcap(read_file(file("a.mcap")));
  ASSERT_TRUE(p.complete) << p.stopped;
  ASSERT_EQ(p.chunks.size(), 2U);
  EXPECT_LT(p.schema_offsets.at(s), p.channel_offsets.at(a));
  EXPECT_LT(p.channel_offsets.at(a), p.chunks[0].offset);
  EXPECT_GT(p.channel_offsets.at(b), p.chunks[0].offset);
  EXPECT_LT(p.channel_offsets.at(b), p.chunks[1].offset);
  EXPECT_EQ(p.chunks[1].start_time, 15U);
  EXPECT_EQ(p.chunks[1].end_time, 20U);
  EXPECT_EQ(p.stat_start, 10U);
  EXPECT_EQ(p.stat_end, 20U);
}

TEST_F(McapWriterTest, MessageLargerThanAChunk) {
  McapWriter w;
  McapOptions o;
  o.chunk_size = 100;
  w.open(file("a.mcap"), o);
  const auto c = w.add_channel(0, "/raw", "octets");  // schema 0: none
  Bytes big(100'000);
  for (std::size_t i = 0; i < big.size(); ++i) {
    big[i] = static_cast<std::uint8_t>(i * i);
  }
  w.write(c, 7, 1, 2, big);
  w.write(c, 8, 3, 4, {});
  w.close();
  const Parsed p = parse_mcap(read_file(file("a.mcap")));
  ASSERT_TRUE(p.complete) << p.stopped;
  ASSERT_EQ(p.messages.size(), 2U);
  EXPECT_EQ(p.messages[0].data, big);
  EXPECT_TRUE(p.messages[1].data.empty());
  EXPECT_EQ(p.chunks.size(), 2U);
  EXPECT_EQ(p.channels.at(c).schema_id, 0);
}

// --- truncated files ---------------------------------------------------------------------------

// Cut at every chunk boundary, right after its message indexes, and in the middle of each
// chunk: a streaming pass yields exactly the messages of the complete chunks.
TEST_F(McapWriterTest, TruncatedFilesYieldEveryCompleteChunk) {
  McapOptions o;
  o.chunk_size = 2048;
  const auto written = write_closed("a.mcap", 200, o);
  const Bytes full = read_file(file("a.mcap"));
  const Parsed p = parse_mcap(full);
  ASSERT_TRUE(p.complete);
  ASSERT_GT(p.chunks.size(), 4U);
  std::size_t before = 0;  // messages in the chunks before chunk i
  std::vector<std::size_t> per_chunk;
  for (const auto& ck : p.chunks) {
    std::size_t n = 0;
    for (const auto& [id, off] : ck.message_index_offsets) {
      Cursor c(full.data() + off + 9 + 2, 4);
      n += c.get<std::uint32_t>() / 16;
    }
    per_chunk.push_back(n);
  }
  for (std::size_t i = 0; i < p.chunks.size(); ++i) {
    const auto& ck = p.chunks[i];
    const std::size_t cuts[] = {ck.offset,
                                ck.offset + 5,
                                ck.offset + ck.length / 2,
                                ck.offset + ck.length - 1,
                                ck.offset + ck.length,
                                ck.offset + ck.length + ck.message_index_length};
    for (unsigned long k : cuts) {
      const Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(k));
      const Parsed t = parse_mcap(cut);
      ASSERT_FALSE(HasFailure()) << "cut at " << k;
      EXPECT_FALSE(t.data_end);
      const std::size_t expect = before + (k >= ck.offset + ck.length ? per_chunk[i] : 0);
      ASSERT_EQ(t.messages.size(), expect) << "cut at " << k;
      EXPECT_TRUE(std::equal(t.messages.begin(), t.messages.end(), written.begin()));
    }
    before += per_chunk[i];
  }
  EXPECT_EQ(before, written.size());
}

// A writer killed with SIGKILL while a chunk is being filled: the file holds every chunk the
// writer had completed, readable to its end.
TEST_F(McapWriterTest, SigkilledWriterLeavesCompleteChunks) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string path = file("killed.mcap");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    McapWriter w;
    McapOptions o;
    o.chunk_size = 3000;
    w.open(path, o);
    write_sample(w, 333);
    const auto st = w.statistics();
    if (st.messages_on_disk >= st.message_count) {
      ::_exit(5);  // a chunk is being filled
    }
    const std::uint64_t counts[2] = {st.messages_on_disk, st.chunk_count};
    if (::write(fds[1], counts, sizeof counts) != sizeof counts) {
      ::_exit(3);
    }
    ::raise(SIGKILL);
    ::_exit(4);
  }
  ::close(fds[1]);
  std::uint64_t counts[2] = {0, 0};
  const ssize_t got = ::read(fds[0], counts, sizeof counts);
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  ASSERT_EQ(got, static_cast<ssize_t>(sizeof counts));
  ASSERT_GT(counts[1], 3U);
  const Parsed p = parse_mcap(read_file(path));
  EXPECT_FALSE(p.data_end);
  EXPECT_EQ(p.stopped, "") << "the file ends after the last complete chunk's indexes";
  EXPECT_EQ(p.messages.size(), counts[0]);
  EXPECT_EQ(p.chunks.size(), counts[1]);
  EXPECT_EQ(p.channels.size(), 3U);
}

// --- errors ------------------------------------------------------------------------------------

TEST_F(McapWriterTest, BadPathThrowsWithPathAndErrnoText) {
  McapWriter w;
  const std::string path = file("no/such/dir/a.mcap");
  try {
    w.open(path);
    FAIL() << "no exception";
  } catch (const McapError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::generic_category().message(ENOENT)),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(w.is_open());
  EXPECT_THROW(w.write(1, 0, 0, 0, {}), std::logic_error);
  w.close();  // nothing to do
}

TEST_F(McapWriterTest, DiskFullAtOpenThrows) {
  if (::access("/dev/full", W_OK) != 0) {
    GTEST_SKIP() << "no /dev/full";
  }
  McapWriter w;
  try {
    w.open("/dev/full");
    FAIL() << "no exception";
  } catch (const McapError& e) {
    EXPECT_EQ(e.error_number(), ENOSPC);
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(w.is_open());
}

// A file size limit (EFBIG) in the middle of the stream stands in for a full disk: the error
// names the path and errno, the writer closes, and the file stays readable up to its last
// complete chunk.
TEST_F(McapWriterTest, WriteErrorMidStreamThrowsAndKeepsCompleteChunks) {
  const std::string path = file("limited.mcap");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{20'000, 20'000};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    McapWriter w;
    McapOptions o;
    o.chunk_size = 3000;
    o.compression = McapCompression::none;
    w.open(path, o);
    try {
      write_sample(w, 100'000);
      ::_exit(10);  // never full
    } catch (const McapError& e) {
      const bool named = std::string(e.what()).find(path) != std::string::npos;
      if (e.error_number() != EFBIG || !named || w.is_open()) {
        ::_exit(11);
      }
    }
    try {
      w.write(1, 0, 0, 0, {});
      ::_exit(12);
    } catch (const std::logic_error&) {
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const Parsed p = parse_mcap(read_file(path));
  EXPECT_FALSE(p.data_end);
  EXPECT_GT(p.chunks.size(), 2U);
  EXPECT_LE(std::filesystem::file_size(path), 20'000U);
}

TEST_F(McapWriterTest, MisuseThrows) {
  McapWriter w;
  EXPECT_THROW(w.add_schema("a", "ros2msg", ""), std::logic_error);
  w.open(file("a.mcap"));
  EXPECT_THROW(w.open(file("b.mcap")), std::logic_error);
  EXPECT_THROW(w.add_channel(3, "/x", "cdr"), std::invalid_argument);
  EXPECT_THROW(w.write(1, 0, 0, 0, {}), std::invalid_argument);
  const auto c = w.add_channel(0, "/x", "cdr");
  EXPECT_THROW(w.write(static_cast<std::uint16_t>(c + 1), 0, 0, 0, {}), std::invalid_argument);
  w.close();
  w.close();
  EXPECT_TRUE(parse_mcap(read_file(file("a.mcap"))).complete);
  // The same object opens a new file after close.
  w.open(file("b.mcap"));
  EXPECT_EQ(w.add_channel(0, "/y", "cdr"), 1);
  w.close();
  const Parsed p = parse_mcap(read_file(file("b.mcap")));
  ASSERT_TRUE(p.complete);
  EXPECT_EQ(p.channels.at(1).topic, "/y");
}

// --- CDR layouts -------------------------------------------------------------------------------

TEST(CdrWriter, AlignmentIsRelativeToTheEncapsulationHeader) {
  CdrWriter w;
  w.write(std::uint8_t{0xAB});
  w.write(1.0);  // 7 bytes of padding: offset 1 → 8 after the header
  w.write_bool(true);
  const std::uint16_t arr[3] = {1, 2, 0x0302};
  w.write_array(std::span<const std::uint16_t>(arr));  // 1 byte pad, no length
  w.write(std::int64_t{-2});
  w.write_char('z');
  w.write_sequence(std::span<const std::int16_t>());                     // 3 pad + count 0
  w.write_string("");                                                    // length 1: the NUL
  const Bytes expect = {0x00, 0x01, 0x00, 0x00,                          // CDR_LE
                        0xAB, 0,    0,    0,    0,    0,    0,    0,     // u8 + pad
                        0,    0,    0,    0,    0,    0,    0xF0, 0x3F,  // 1.0
                        0x01, 0,                                         // bool + pad
                        1,    0,    2,    0,    2,    3,                 // u16[3]
                        0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // i64 at 24
                        'z',  0,    0,    0,    0,    0,    0,    0,     // char, pad, count
                        1,    0,    0,    0,    0};                      // "" : len 1, NUL
  EXPECT_EQ(Bytes(w.bytes().begin(), w.bytes().end()), expect);
  w.reset();
  EXPECT_EQ(w.size(), 4U);
}

Bytes cdr(const auto& m) {
  CdrWriter w;
  const auto b = ros2::encode(w, m);
  return {b.begin(), b.end()};
}

TEST(CdrWriter, TimeAndHeader) {
  EXPECT_EQ(cdr(ros2::Time{1, 2}), (Bytes{0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0}));
  EXPECT_EQ(cdr(ros2::Header{{10, 500}, "map"}),
            (Bytes{0, 1, 0, 0, 10, 0, 0, 0, 0xF4, 1, 0, 0, 4, 0, 0, 0, 'm', 'a', 'p', 0}));
  const auto t = ros2::time_from_ns(1'700'000'123'000'000'456ULL);
  EXPECT_EQ(t.sec, 1'700'000'123);
  EXPECT_EQ(t.nanosec, 456U);
}

TEST(CdrWriter, Twist) {
  ros2::Twist m;
  m.linear.x = 1.0;
  m.angular.z = -0.5;
  Bytes e = {0, 1, 0, 0};
  const Bytes one = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F}, zero(8, 0),
              minus_half = {0, 0, 0, 0, 0, 0, 0xE0, 0xBF};
  for (const Bytes* d : {&one, &zero, &zero, &zero, &zero, &minus_half}) {
    e.insert(e.end(), d->begin(), d->end());
  }
  EXPECT_EQ(cdr(m), e);
}

TEST(CdrWriter, PoseStampedPadsAfterTheFrameId) {
  ros2::PoseStamped m;
  m.header = {{1, 2}, "odom"};
  m.pose.position = {1.5, -2.0, 0.0};
  Bytes e = {0, 1, 0,   0,   1,   0,   0, 0, 2, 0, 0, 0, 5, 0,
             0, 0, 'o', 'd', 'o', 'm', 0, 0, 0, 0, 0, 0, 0, 0};  // "odom\0" ends at 17: 7 bytes of
                                                                 // padding to 24
  const Bytes d15 = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F}, dm2 = {0, 0, 0, 0, 0, 0, 0, 0xC0}, zero(8, 0),
              one = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F};
  for (const Bytes* d : {&d15, &dm2, &zero, &zero, &zero, &zero, &one}) {
    e.insert(e.end(), d->begin(), d->end());
  }
  EXPECT_EQ(e.size(), 84U);
  EXPECT_EQ(cdr(m), e);
}

TEST(CdrWriter, LaserScan) {
  ros2::LaserScan m;
  m.header = {{3, 4}, "laser"};
  m.angle_min = -1.0F;
  m.angle_max = 1.0F;
  m.angle_increment = 0.5F;
  m.time_increment = 0.0F;
  m.scan_time = 0.25F;
  m.range_min = 0.125F;
  m.range_max = 8.0F;
  m.ranges = {1.0F, 2.0F, 0.5F};
  const Bytes e = {0, 1, 0,    0,                                   //
                   3, 0, 0,    0,    4,   0,   0,    0,             // stamp
                   6, 0, 0,    0,    'l', 'a', 's',  'e',  'r', 0,  // frame_id
                   0, 0,                                            // pad to 20
                   0, 0, 0x80, 0xBF, 0,   0,   0x80, 0x3F,          // -1, 1
                   0, 0, 0,    0x3F, 0,   0,   0,    0,             // 0.5, 0
                   0, 0, 0x80, 0x3E, 0,   0,   0,    0x3E,          // .25, .125
                   0, 0, 0,    0x41,                                // 8
                   3, 0, 0,    0,    0,   0,   0x80, 0x3F,          // ranges
                   0, 0, 0,    0x40, 0,   0,   0,    0x3F,          //
                   0, 0, 0,    0};                                  // intensities
  EXPECT_EQ(cdr(m), e);
}

TEST(Ros2Schemas, DependenciesFollowRosbag2Separators) {
  const auto s = ros2::pose_stamped_schema();
  EXPECT_EQ(s.name, "geometry_msgs/msg/PoseStamped");
  const std::string sep(80, '=');
  EXPECT_EQ(
      s.text.rfind("std_msgs/Header header\nPose pose\n" + sep + "\nMSG: std_msgs/Header\n", 0), 0U)
      << s.text;
  for (const char* dep : {"builtin_interfaces/Time", "geometry_msgs/Pose", "geometry_msgs/Point",
                          "geometry_msgs/Quaternion"}) {
    EXPECT_NE(s.text.find("\n" + sep + "\nMSG: " + std::string(dep) + "\n"), std::string::npos)
        << dep;
  }
  EXPECT_EQ(ros2::time_schema().text, "int32 sec\nuint32 nanosec\n");
  EXPECT_EQ(ros2::twist_schema().name, "geometry_msgs/msg/Twist");
  EXPECT_NE(ros2::laser_scan_schema().text.find("float32[] ranges\n"), std::string::npos);
  EXPECT_EQ(ros2::header_schema().text,
            "builtin_interfaces/Time stamp\nstring frame_id\n" + sep +
                "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n");
}

}  // namespace
