// The MCAP writer: record layouts as in the specification (https://mcap.dev/spec): every
// record is <opcode u8><content length u64 LE><content>; strings and byte arrays carry a u32
// length, maps and arrays a u32 byte length; every integer is little-endian.
#include "server/record/mcap_writer.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <array>
#include <cerrno>
#include <limits>
#include <system_error>
#include <utility>
#include <vector>

#include "server/record/mcap_records.hpp"

namespace fuzzynav::record {
namespace {

using namespace mcap;  // NOLINT(google-build-using-namespace): the opcodes

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void put(Bytes& out, T value) {
  static_assert(std::is_unsigned_v<T>);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  }
}

void put_bytes(Bytes& out, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + size);
}

void put_string(Bytes& out, std::string_view s) {
  put(out, static_cast<std::uint32_t>(s.size()));
  put_bytes(out, s.data(), s.size());
}

void patch_u32(Bytes& out, std::size_t at, std::uint32_t value) {
  for (std::size_t i = 0; i < 4; ++i) {
    out[at + i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

void patch_u64(Bytes& out, std::size_t at, std::uint64_t value) {
  for (std::size_t i = 0; i < 8; ++i) {
    out[at + i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

// Starts a record (opcode and a length placeholder); returns where its length is.
std::size_t begin_record(Bytes& out, Opcode op) {
  out.push_back(op);
  const std::size_t at = out.size();
  put(out, std::uint64_t{0});
  return at;
}

void end_record(Bytes& out, std::size_t length_at) {
  patch_u64(out, length_at, out.size() - length_at - 8);
}

std::uint32_t crc_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  // zlib's crc32 is the CRC-32 (ISO-HDLC) that MCAP names; fed in blocks below 4 GiB.
  while (size > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(size, 1U << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, data, n));
    data += n;
    size -= n;
  }
  return crc;
}

// errno's text (thread-safe, unlike strerror).
std::string errno_text(int error_number) {
  return std::generic_category().message(error_number);
}

}  // namespace

McapError::McapError(const std::string& what, const std::string& path, int error_number)
    : std::runtime_error(what + " '" + path + "'" +
                         (error_number != 0 ? ": " + errno_text(error_number) : std::string())),
      path_(path),
      errno_(error_number) {}

struct McapWriter::State {
  struct Schema {
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t schema_id = 0;
    std::string topic, encoding;
    Metadata metadata;
    std::uint64_t message_count = 0;
    // This chunk's (log_time, offset in the uncompressed chunk) of the channel's messages.
    std::vector<std::pair<std::uint64_t, std::uint64_t>> index;
  };
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, chunk_start = 0, chunk_length = 0;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
    std::uint64_t message_index_length = 0, compressed_size = 0, uncompressed_size = 0;
  };

  int fd = -1;
  std::string path;
  McapOptions options;
  std::uint64_t offset = 0;  // bytes in the file
  std::uint32_t data_crc = 0;
  ZSTD_CCtx* zstd = nullptr;

  std::vector<Schema> schemas;    // id = index + 1
  std::vector<Channel> channels;  // id = index + 1

  Bytes chunk;  // the uncompressed records of the chunk being filled
  std::uint64_t chunk_start_time = 0, chunk_end_time = 0, chunk_messages = 0;
  Bytes compressed, head, tail;  // reused buffers

  std::vector<ChunkIndex> chunk_indexes;
  struct MetadataIndex {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes;
  McapStatistics stats;
  std::uint64_t start_time = 0, end_time = 0;

  ~State() {
    if (zstd != nullptr) {
      ZSTD_freeCCtx(zstd);
    }
    if (fd >= 0) {
      ::close(fd);
    }
  }

  static void require_open(const std::unique_ptr<State>& s, const char* what) {
    if (!s || s->fd < 0) {
      throw std::logic_error(std::string("McapWriter::") + what + ": no file is open" +
                             (!s || s->path.empty() ? std::string() : " ('" + s->path + "')"));
    }
  }

  // An I/O error closes the file: what is on disk stays (readable to its last complete
  // chunk); the writer is then closed.
  [[noreturn]] void fail(const std::string& what, int error_number) {
    if (fd >= 0) {
      ::close(fd);
    }
    fd = -1;
    throw McapError(what, path, error_number);
  }

  // Writes every byte of the buffers with writev(2), retrying on EINTR and short writes.
  void write_all(std::span<const std::span<const std::uint8_t>> parts, bool in_data_section) {
    std::array<iovec, 4> iov{};
    std::size_t count = 0;
    for (const auto& part : parts) {
      if (part.empty()) {
        continue;
      }
      if (count == iov.size()) {
        throw std::logic_error("McapWriter: too many parts");
      }
      iov[count++] = {const_cast<std::uint8_t*>(part.data()), part.size()};
      if (in_data_section) {
        data_crc = crc_update(data_crc, part.data(), part.size());
      }
    }
    std::size_t first = 0;
    while (first < count) {
      const ssize_t n = ::writev(fd, &iov[first], static_cast<int>(count - first));
      if (n < 0) {
        if (errno == EINTR) {
          continue;
        }
        fail("cannot write", errno);
      }
      if (n == 0) {
        fail("cannot write (no progress)", EIO);
      }
      offset += static_cast<std::uint64_t>(n);
      auto left = static_cast<std::size_t>(n);
      while (first < count && left >= iov[first].iov_len) {
        left -= iov[first].iov_len;
        ++first;
      }
      if (left > 0) {
        iov[first].iov_base = static_cast<std::uint8_t*>(iov[first].iov_base) + left;
        iov[first].iov_len -= left;
      }
    }
  }

  void write_all(const Bytes& bytes, bool in_data_section) {
    const std::array<std::span<const std::uint8_t>, 1> parts{std::span(bytes)};
    write_all(parts, in_data_section);
  }

  static void put_schema(Bytes& out, std::uint16_t id, const Schema& s) {
    const auto at = begin_record(out, kSchema);
    put(out, id);
    put_string(out, s.name);
    put_string(out, s.encoding);
    put_string(out, s.data);  // bytes with a u32 length: the same layout as a string
    end_record(out, at);
  }

  static void put_channel(Bytes& out, std::uint16_t id, const Channel& c) {
    const auto at = begin_record(out, kChannel);
    put(out, id);
    put(out, c.schema_id);
    put_string(out, c.topic);
    put_string(out, c.encoding);
    const std::size_t map_at = out.size();
    put(out, std::uint32_t{0});
    for (const auto& [key, value] : c.metadata) {
      put_string(out, key);
      put_string(out, value);
    }
    patch_u32(out, map_at, static_cast<std::uint32_t>(out.size() - map_at - 4));
    end_record(out, at);
  }

  // Compresses the chunk being filled and writes it with its message indexes.
  void write_chunk() {
    if (chunk_messages == 0) {
      return;
    }
    const std::uint32_t crc =
        crc_update(static_cast<std::uint32_t>(::crc32(0, nullptr, 0)), chunk.data(), chunk.size());
    std::span<const std::uint8_t> payload(chunk);
    std::string_view compression;
    if (options.compression == McapCompression::zstd) {
      compressed.resize(ZSTD_compressBound(chunk.size()));
      const std::size_t n =
          ZSTD_compress2(zstd, compressed.data(), compressed.size(), chunk.data(), chunk.size());
      if (ZSTD_isError(n) != 0) {
        fail(std::string("zstd compression failed (") + ZSTD_getErrorName(n) + ") for", 0);
      }
      payload = std::span<const std::uint8_t>(compressed.data(), n);
      compression = "zstd";
    }

    head.clear();
    const auto at = begin_record(head, kChunk);
    put(head, chunk_start_time);
    put(head, chunk_end_time);
    put(head, static_cast<std::uint64_t>(chunk.size()));
    put(head, crc);
    put_string(head, compression);
    put(head, static_cast<std::uint64_t>(payload.size()));
    patch_u64(head, at, head.size() - at - 8 + payload.size());

    ChunkIndex ci;
    ci.start_time = chunk_start_time;
    ci.end_time = chunk_end_time;
    ci.chunk_start = offset;
    ci.chunk_length = head.size() + payload.size();
    ci.compressed_size = payload.size();
    ci.uncompressed_size = chunk.size();

    // One Message Index per channel with messages in this chunk, right after the chunk.
    tail.clear();
    for (std::size_t i = 0; i < channels.size(); ++i) {
      auto& index = channels[i].index;
      if (index.empty()) {
        continue;
      }
      const auto id = static_cast<std::uint16_t>(i + 1);
      ci.message_index_offsets.emplace_back(id, ci.chunk_start + ci.chunk_length + tail.size());
      const auto mi = begin_record(tail, kMessageIndex);
      put(tail, id);
      put(tail, static_cast<std::uint32_t>(index.size() * 16));
      for (const auto& [log_time, message_offset] : index) {
        put(tail, log_time);
        put(tail, message_offset);
      }
      end_record(tail, mi);
      index.clear();
    }
    ci.message_index_length = tail.size();

    const std::array<std::span<const std::uint8_t>, 3> parts{std::span(head), payload,
                                                             std::span(tail)};
    write_all(parts, true);
    chunk_indexes.push_back(std::move(ci));
    stats.messages_on_disk += chunk_messages;
    ++stats.chunk_count;
    stats.bytes_on_disk = offset;
    chunk.clear();
    chunk_messages = 0;
  }

  void write_end() {
    write_chunk();
    Bytes out;
    const auto de = begin_record(out, kDataEnd);
    put(out, data_crc);
    end_record(out, de);
    const std::uint64_t summary_start = offset + out.size();

    // The summary: one group per record kind, each located by a Summary Offset record.
    struct Group {
      Opcode op;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Opcode op, auto&& body) {
      const std::size_t begin = out.size();
      body();
      if (out.size() > begin) {
        groups.push_back({op, offset + begin, static_cast<std::uint64_t>(out.size() - begin)});
      }
    };
    group(kSchema, [&] {
      for (std::size_t i = 0; i < schemas.size(); ++i) {
        put_schema(out, static_cast<std::uint16_t>(i + 1), schemas[i]);
      }
    });
    group(kChannel, [&] {
      for (std::size_t i = 0; i < channels.size(); ++i) {
        put_channel(out, static_cast<std::uint16_t>(i + 1), channels[i]);
      }
    });
    group(kStatistics, [&] {
      const auto at = begin_record(out, kStatistics);
      put(out, stats.message_count);
      put(out, static_cast<std::uint16_t>(schemas.size()));
      put(out, static_cast<std::uint32_t>(channels.size()));
      put(out, std::uint32_t{0});  // attachments
      put(out, static_cast<std::uint32_t>(metadata_indexes.size()));
      put(out, static_cast<std::uint32_t>(chunk_indexes.size()));
      put(out, start_time);
      put(out, end_time);
      const std::size_t map_at = out.size();
      put(out, std::uint32_t{0});
      for (std::size_t i = 0; i < channels.size(); ++i) {
        put(out, static_cast<std::uint16_t>(i + 1));
        put(out, channels[i].message_count);
      }
      patch_u32(out, map_at, static_cast<std::uint32_t>(out.size() - map_at - 4));
      end_record(out, at);
    });
    group(kChunkIndex, [&] {
      for (const auto& ci : chunk_indexes) {
        const auto at = begin_record(out, kChunkIndex);
        put(out, ci.start_time);
        put(out, ci.end_time);
        put(out, ci.chunk_start);
        put(out, ci.chunk_length);
        put(out, static_cast<std::uint32_t>(ci.message_index_offsets.size() * 10));
        for (const auto& [id, mi_offset] : ci.message_index_offsets) {
          put(out, id);
          put(out, mi_offset);
        }
        put(out, ci.message_index_length);
        put_string(out, options.compression == McapCompression::zstd ? "zstd" : "");
        put(out, ci.compressed_size);
        put(out, ci.uncompressed_size);
        end_record(out, at);
      }
    });
    group(kMetadataIndex, [&] {
      for (const auto& mi : metadata_indexes) {
        const auto at = begin_record(out, kMetadataIndex);
        put(out, mi.offset);
        put(out, mi.length);
        put_string(out, mi.name);
        end_record(out, at);
      }
    });

    const std::uint64_t summary_offset_start = offset + out.size();
    for (const auto& g : groups) {
      const auto at = begin_record(out, kSummaryOffset);
      out.push_back(g.op);
      put(out, g.start);
      put(out, g.length);
      end_record(out, at);
    }

    // The footer's length is written first: the summary CRC covers it.
    out.push_back(kFooter);
    put(out, std::uint64_t{8 + 8 + 4});
    put(out, summary_start);
    put(out, summary_offset_start);
    // The summary CRC covers the summary, the summary offsets and the footer up to this field.
    const auto crc_from = static_cast<std::size_t>(summary_start - offset);
    put(out, crc_update(static_cast<std::uint32_t>(::crc32(0, nullptr, 0)), out.data() + crc_from,
                        out.size() - crc_from));
    put_bytes(out, kMagic.data(), kMagic.size());
    write_all(out, false);
    stats.bytes_on_disk = offset;
  }
};

McapWriter::McapWriter() : s_(std::make_unique<State>()) {}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor reports nothing
  }
}

McapWriter::McapWriter(McapWriter&&) noexcept = default;
McapWriter& McapWriter::operator=(McapWriter&&) noexcept = default;

void McapWriter::open(const std::string& path, const McapOptions& options) {
  if (s_ && s_->fd >= 0) {
    throw std::logic_error("McapWriter::open: '" + s_->path + "' is still open");
  }
  s_ = std::make_unique<State>();
  s_->path = path;
  s_->options = options;
  if (options.compression == McapCompression::zstd) {
    s_->zstd = ZSTD_createCCtx();
    if (s_->zstd == nullptr) {
      throw McapError("cannot create a zstd context for", path, ENOMEM);
    }
    const std::size_t r =
        ZSTD_CCtx_setParameter(s_->zstd, ZSTD_c_compressionLevel, options.zstd_level);
    if (ZSTD_isError(r) != 0) {
      throw std::invalid_argument("McapWriter::open: bad zstd level " +
                                  std::to_string(options.zstd_level));
    }
  }
  s_->fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s_->fd < 0) {
    throw McapError("cannot create", path, errno);
  }
  s_->data_crc = static_cast<std::uint32_t>(::crc32(0, nullptr, 0));
  Bytes out;
  put_bytes(out, kMagic.data(), kMagic.size());
  const auto at = begin_record(out, kHeader);
  put_string(out, options.profile);
  put_string(out, options.library);
  end_record(out, at);
  s_->write_all(out, true);
  s_->stats.bytes_on_disk = s_->offset;
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  State::require_open(s_, "add_schema");
  if (s_->schemas.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error("McapWriter::add_schema: 65535 schemas already");
  }
  s_->schemas.push_back({std::string(name), std::string(encoding), std::string(data)});
  const auto id = static_cast<std::uint16_t>(s_->schemas.size());
  Bytes out;
  State::put_schema(out, id, s_->schemas.back());
  s_->write_all(out, true);
  s_->stats.schema_count = id;
  s_->stats.bytes_on_disk = s_->offset;
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding, const Metadata& metadata) {
  State::require_open(s_, "add_channel");
  if (schema_id > s_->schemas.size()) {
    throw std::invalid_argument("McapWriter::add_channel: no schema " + std::to_string(schema_id) +
                                " (topic " + std::string(topic) + ")");
  }
  if (s_->channels.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error("McapWriter::add_channel: 65535 channels already");
  }
  State::Channel c;
  c.schema_id = schema_id;
  c.topic = topic;
  c.encoding = message_encoding;
  c.metadata = metadata;
  s_->channels.push_back(std::move(c));
  const auto id = static_cast<std::uint16_t>(s_->channels.size());
  Bytes out;
  State::put_channel(out, id, s_->channels.back());
  s_->write_all(out, true);
  s_->stats.channel_count = id;
  s_->stats.bytes_on_disk = s_->offset;
  return id;
}

void McapWriter::add_metadata(std::string_view name, const Metadata& metadata) {
  State::require_open(s_, "add_metadata");
  Bytes out;
  const auto at = begin_record(out, kMetadata);
  put_string(out, name);
  const std::size_t map_at = out.size();
  put(out, std::uint32_t{0});
  for (const auto& [key, value] : metadata) {
    put_string(out, key);
    put_string(out, value);
  }
  patch_u32(out, map_at, static_cast<std::uint32_t>(out.size() - map_at - 4));
  end_record(out, at);
  const std::uint64_t record_offset = s_->offset;
  s_->write_all(out, true);
  s_->metadata_indexes.push_back({record_offset, out.size(), std::string(name)});
  s_->stats.bytes_on_disk = s_->offset;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  State::require_open(s_, "write");
  State& s = *s_;
  if (channel_id == 0 || channel_id > s.channels.size()) {
    throw std::invalid_argument("McapWriter::write: no channel " + std::to_string(channel_id));
  }
  auto& channel = s.channels[channel_id - 1];
  channel.index.emplace_back(log_time_ns, s.chunk.size());
  const auto at = begin_record(s.chunk, kMessage);
  put(s.chunk, channel_id);
  put(s.chunk, sequence);
  put(s.chunk, log_time_ns);
  put(s.chunk, publish_time_ns);
  put_bytes(s.chunk, data.data(), data.size());
  end_record(s.chunk, at);

  if (s.chunk_messages == 0) {
    s.chunk_start_time = s.chunk_end_time = log_time_ns;
  } else {
    s.chunk_start_time = std::min(s.chunk_start_time, log_time_ns);
    s.chunk_end_time = std::max(s.chunk_end_time, log_time_ns);
  }
  if (s.stats.message_count == 0) {
    s.start_time = s.end_time = log_time_ns;
  } else {
    s.start_time = std::min(s.start_time, log_time_ns);
    s.end_time = std::max(s.end_time, log_time_ns);
  }
  ++s.chunk_messages;
  ++channel.message_count;
  ++s.stats.message_count;
  if (s.chunk.size() >= s.options.chunk_size) {
    s.write_chunk();
  }
}

void McapWriter::flush() {
  State::require_open(s_, "flush");
  s_->write_chunk();
}

void McapWriter::close() {
  if (!s_ || s_->fd < 0) {
    return;
  }
  s_->write_end();
  const int fd = std::exchange(s_->fd, -1);
  if (::close(fd) != 0) {
    throw McapError("cannot close", s_->path, errno);
  }
}

bool McapWriter::is_open() const {
  return s_ && s_->fd >= 0;
}

const std::string& McapWriter::path() const {
  static const std::string none;
  return s_ ? s_->path : none;
}

McapStatistics McapWriter::statistics() const {
  return s_ ? s_->stats : McapStatistics{};
}

}  // namespace fuzzynav::record
