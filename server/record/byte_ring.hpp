#pragma once
// A bounded single-producer single-consumer ring of variable-size frames (issue 20: the control
// thread hands one frame per recorded robot cycle to the recorder's writer thread). The bytes
// are allocated once, at construction; reserve/commit and peek/release never allocate, lock
// or block: a frame that does not fit is refused, and the producer counts the drop.
//
// Layout: each frame is a 4-byte length followed by its payload, padded to 8 bytes; a frame
// never wraps: when it does not fit before the end of the buffer, a pad marker fills the rest
// and the frame starts at offset 0. head and tail are byte counts that only grow.
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>

namespace fuzzynav::record {

class ByteRing {
 public:
  // The capacity is rounded up to a power of two, at least 4096 bytes.
  explicit ByteRing(std::size_t capacity_bytes)
      : capacity_(std::bit_ceil(capacity_bytes < 4096 ? std::size_t{4096} : capacity_bytes)),
        bytes_(std::make_unique<std::uint8_t[]>(capacity_)) {}

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  // The largest payload reserve() can ever grant.
  [[nodiscard]] std::size_t max_payload() const noexcept { return capacity_ / 2 - kLength; }

  // --- producer thread ---
  // Space for a payload of `size` bytes, or nullptr when the ring has no room for it now (or
  // ever: size > max_payload()). The frame is invisible to the consumer until commit().
  [[nodiscard]] std::uint8_t* reserve(std::size_t size) noexcept {
    if (size > max_payload()) {
      return nullptr;
    }
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::size_t need = padded(size);
    const std::size_t pos = offset(tail);
    const std::size_t to_end = capacity_ - pos;
    const std::size_t skip = need > to_end ? to_end : 0;  // pad to the buffer's start
    if (tail - head + skip + need > capacity_) {
      return nullptr;
    }
    if (skip != 0) {
      store_length(pos, kPad);
    }
    const std::size_t start = offset(tail + skip);
    store_length(start, static_cast<std::uint32_t>(size));
    pending_tail_ = tail + skip + need;
    return bytes_.get() + start + kLength;
  }
  // Publishes the frame of the last successful reserve().
  void commit() noexcept { tail_.store(pending_tail_, std::memory_order_release); }

  // --- consumer thread ---
  // The oldest frame's payload, or an empty span when there is none. Stays valid until
  // release().
  [[nodiscard]] std::span<const std::uint8_t> peek() noexcept {
    std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) {
      return {};
    }
    std::size_t pos = offset(head);
    std::uint32_t size = load_length(pos);
    if (size == kPad) {  // the producer committed the pad with the frame after it
      head += capacity_ - pos;
      pos = 0;
      size = load_length(pos);
    }
    peeked_head_ = head + padded(size);
    return {bytes_.get() + pos + kLength, size};
  }
  // Frees the frame returned by the last non-empty peek().
  void release() noexcept { head_.store(peeked_head_, std::memory_order_release); }

  // Bytes in use (frames, lengths, padding): any thread, approximate while both run.
  [[nodiscard]] std::size_t used() const noexcept {
    return static_cast<std::size_t>(tail_.load(std::memory_order_acquire) -
                                    head_.load(std::memory_order_acquire));
  }

 private:
  static constexpr std::size_t kLength = sizeof(std::uint32_t);
  static constexpr std::uint32_t kPad = 0xFFFF'FFFFU;

  [[nodiscard]] static std::size_t padded(std::size_t size) noexcept {
    return (kLength + size + 7) & ~std::size_t{7};
  }
  [[nodiscard]] std::size_t offset(std::uint64_t count) const noexcept {
    return static_cast<std::size_t>(count & (capacity_ - 1));
  }
  void store_length(std::size_t pos, std::uint32_t v) noexcept {
    std::memcpy(bytes_.get() + pos, &v, kLength);
  }
  [[nodiscard]] std::uint32_t load_length(std::size_t pos) const noexcept {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes_.get() + pos, kLength);
    return v;
  }

  std::size_t capacity_;
  std::unique_ptr<std::uint8_t[]> bytes_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  std::uint64_t peeked_head_ = 0;  // consumer's
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t pending_tail_ = 0;  // producer's
};

}  // namespace fuzzynav::record
