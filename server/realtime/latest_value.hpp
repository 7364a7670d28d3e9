#pragma once
// Latest-value hand-off from writer threads (DDS listeners) to one reader thread (the control
// thread): a triple buffer. The reader never locks, waits or allocates, and a writer never
// waits for the reader; the newest value wins and older unread ones are dropped, which is what
// a controller wants from sensor data. LatestTable holds one per robot slot.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>

namespace fuzzynav::server::realtime {

template <class T>
class LatestValue {
 public:
  // --- writer side: one writer at a time (callers serialise writers; see LatestTable) ---
  [[nodiscard]] T& write_buffer() noexcept { return buffers_[back_]; }
  void publish() noexcept {
    const std::uint8_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
    writes_.fetch_add(1, std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t writes() const noexcept {
    return writes_.load(std::memory_order_relaxed);
  }

  // --- reader side: one reader thread ---
  // Returns the newest value, or nullptr when nothing was ever written. The pointer stays valid
  // until this reader's next call.
  [[nodiscard]] const T* latest() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndexMask;
      has_front_ = true;
    }
    return has_front_ ? &buffers_[front_] : nullptr;
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;

  std::array<T, 3> buffers_{};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  std::atomic<std::uint64_t> writes_{0};
  alignas(64) std::uint8_t back_ = 0;   // writer-owned
  alignas(64) std::uint8_t front_ = 2;  // reader-owned
  bool has_front_ = false;
};

// The newest value per slot, slots [0, capacity). Capacity 0 is a table that holds nothing
// (a topic this process does not read).
template <class T>
class LatestTable {
 public:
  explicit LatestTable(std::size_t capacity)
      : capacity_(capacity), values_(std::make_unique<LatestValue<T>[]>(capacity)) {}

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

  // Writer threads (serialised here): fill(T&) writes the new value in place (no 16 kB copy for
  // a sonar sample) and returns false to discard it; false also for a slot beyond capacity.
  template <class Fill>
  bool write(std::size_t slot, Fill&& fill) {
    if (slot >= capacity_) {
      return false;
    }
    const std::lock_guard lock(write_mutex_);
    LatestValue<T>& value = values_[slot];
    if (!fill(value.write_buffer())) {
      return false;
    }
    value.publish();
    return true;
  }

  // The reader thread: newest value of the slot or nullptr; valid until the next call for it.
  [[nodiscard]] const T* latest(std::size_t slot) noexcept {
    return slot < capacity_ ? values_[slot].latest() : nullptr;
  }

 private:
  std::size_t capacity_;
  std::unique_ptr<LatestValue<T>[]> values_;
  std::mutex write_mutex_;
};

}  // namespace fuzzynav::server::realtime
