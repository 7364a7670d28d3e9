#pragma once
// The reading side of cdr_writer.hpp: plain CDR (XCDR1, little-endian) as CdrWriter writes it,
// each primitive aligned to its size relative to the end of the 4-byte encapsulation header.
// Every read checks the bounds: a short or malformed message throws CdrError, never reads past
// the buffer.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace fuzzynav::record {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CdrReader {
 public:
  static constexpr std::size_t kHeaderSize = 4;

  explicit CdrReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {
    if (bytes_.size() < kHeaderSize || bytes_[0] != 0x00 || bytes_[1] != 0x01) {
      throw CdrError("not a little-endian plain CDR message (encapsulation header)");
    }
    pos_ = kHeaderSize;
  }

  bool read_bool() {
    const std::uint8_t b = byte();
    if (b > 1) {
      throw CdrError("bool byte " + std::to_string(b) + " at " + std::to_string(pos_ - 1));
    }
    return b == 1;
  }

  template <typename T>
  requires(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) T read() {
    align(sizeof(T));
    need(sizeof(T));
    using U = std::conditional_t<
        sizeof(T) == 1, std::uint8_t,
        std::conditional_t<sizeof(T) == 2, std::uint16_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    U bits = 0;
    for (std::size_t i = 0; i < sizeof(U); ++i) {
      bits = static_cast<U>(bits | static_cast<U>(static_cast<U>(bytes_[pos_ + i]) << (8 * i)));
    }
    pos_ += sizeof(U);
    return std::bit_cast<T>(bits);
  }

  std::string read_string() {
    const auto n = read<std::uint32_t>();
    if (n == 0) {
      throw CdrError("string without its terminating NUL at " + std::to_string(pos_));
    }
    need(n);
    if (bytes_[pos_ + n - 1] != 0) {
      throw CdrError("string not NUL-terminated at " + std::to_string(pos_));
    }
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n - 1);
    pos_ += n;
    return s;
  }

  // A sequence length, checked against `max` elements.
  std::uint32_t read_sequence_length(std::uint32_t max) {
    const auto n = read<std::uint32_t>();
    if (n > max) {
      throw CdrError("sequence of " + std::to_string(n) + " elements, at most " +
                     std::to_string(max) + " allowed");
    }
    return n;
  }

  void align(std::size_t n) {
    const std::size_t rel = pos_ - kHeaderSize;
    const std::size_t pad = (n - rel % n) % n;
    need(pad);
    pos_ += pad;
  }

  // Up to 3 bytes of padding may follow the last field (rosbag2 pads to 4).
  [[nodiscard]] bool at_end() const { return bytes_.size() - pos_ < 4; }
  [[nodiscard]] std::size_t position() const { return pos_; }

 private:
  std::uint8_t byte() {
    need(1);
    return bytes_[pos_++];
  }
  void need(std::size_t n) const {
    if (n > bytes_.size() - pos_) {
      throw CdrError("message ends at byte " + std::to_string(bytes_.size()) + ", " +
                     std::to_string(n) + " more needed at " + std::to_string(pos_));
    }
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace fuzzynav::record
