#pragma once
// A small plain-CDR (XCDR1, little-endian) serializer for ROS 2 messages, the `cdr` message
// encoding of MCAP's ros2 profile: a 4-byte encapsulation header 00 01 00 00 (CDR_LE, no
// options), then the fields in declaration order, each primitive aligned to its size (8-byte
// types to 8, as XCDR1 does) relative to the end of the encapsulation header; strings as a u32
// length counting the terminating NUL, the bytes and the NUL; sequences as a u32 element count
// and the elements; fixed arrays as the elements alone; bool as one byte 0 or 1.
//
// The buffer is reused: reset() keeps its capacity, so a writer thread that serializes the same
// message types cycle after cycle stops allocating once the largest message was seen.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace fuzzynav::record {

class CdrWriter {
 public:
  static constexpr std::size_t kHeaderSize = 4;

  CdrWriter() { reset(); }

  // Starts a new message: only the encapsulation header stays.
  void reset() {
    buf_.clear();
    for (std::uint8_t b : {0x00, 0x01, 0x00, 0x00}) {
      buf_.push_back(b);
    }
  }

  void write_bool(bool v) { buf_.push_back(v ? 1 : 0); }
  void write_char(char v) { buf_.push_back(static_cast<std::uint8_t>(v)); }

  // Integers and floating point: aligned to their size, little-endian.
  template <typename T>
  requires(std::is_arithmetic_v<T> && !std::is_same_v<T, bool> &&
           !std::is_same_v<T, char>) void write(T v) {
    align(sizeof(T));
    put(v);
  }

  void write_string(std::string_view s) {
    write(static_cast<std::uint32_t>(s.size() + 1));
    buf_.insert(buf_.end(), s.begin(), s.end());
    buf_.push_back(0);
  }

  void write_sequence_length(std::uint32_t n) { write(n); }

  // A fixed-size array T[N]: its elements, no length.
  template <typename T>
  void write_array(std::span<const T> values) {
    if (values.empty()) {
      return;
    }
    align(sizeof(T));
    for (const T& v : values) {
      put(v);
    }
  }

  // A sequence T[] (or T[<=N]): the element count, then the elements.
  template <typename T>
  void write_sequence(std::span<const T> values) {
    write_sequence_length(static_cast<std::uint32_t>(values.size()));
    write_array(values);
  }

  // Pads with zeros so that the next byte sits at a multiple of n after the header.
  void align(std::size_t n) {
    const std::size_t pos = buf_.size() - kHeaderSize;
    const std::size_t pad = (n - pos % n) % n;
    buf_.insert(buf_.end(), pad, 0);
  }

  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return buf_; }
  [[nodiscard]] std::size_t size() const { return buf_.size(); }

 private:
  template <typename T>
  void put(T v) {
    using U = std::conditional_t<
        sizeof(T) == 1, std::uint8_t,
        std::conditional_t<sizeof(T) == 2, std::uint16_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    static_assert(sizeof(U) == sizeof(T));
    const U bits = std::bit_cast<U>(v);
    for (std::size_t i = 0; i < sizeof(U); ++i) {
      buf_.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
    }
  }

  std::vector<std::uint8_t> buf_;
};

}  // namespace fuzzynav::record
