#pragma once
// Fixed-capacity per-robot tables. A robot gets a slot with its first sample (claimed by a
// writer thread, a DDS listener); the one reader thread (the control thread) reads the slots
// without locks. Slots are recycled: only the reader releases one (an expired or evicted
// robot), and a writer claims only free slots, so a slot's id never changes while it is live
// and the reader never sees a half-written one. Writers serialise on a mutex (never real-time).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>

#include "server/transport/fixed_string.hpp"
#include "server/transport/latest_value.hpp"

namespace fuzzynav::server::transport {

class RobotDirectory {
 public:
  explicit RobotDirectory(std::size_t capacity)
      : capacity_(capacity),
        ids_(std::make_unique<RobotId[]>(capacity)),
        states_(std::make_unique<std::atomic<std::uint32_t>[]>(capacity)) {}

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  // Slots ever claimed are below size() (a high-water mark; some may be free again).
  [[nodiscard]] std::size_t size() const noexcept { return size_.load(std::memory_order_acquire); }

  // Slot state: claim generation * 2 + 1 while live, * 2 once released; 0: never claimed.
  // Each claim moves the generation on, so a reader tells a new owner from the old one.
  [[nodiscard]] std::uint32_t state(std::size_t slot) const noexcept {
    return states_[slot].load(std::memory_order_acquire);
  }
  [[nodiscard]] static bool is_live(std::uint32_t state) noexcept { return (state & 1U) != 0; }
  [[nodiscard]] bool live(std::size_t slot) const noexcept { return is_live(state(slot)); }
  // Stable while the slot is live: for the reader thread, and for any thread of a transport
  // whose slots are never released (robot and operator roles).
  [[nodiscard]] const RobotId& id(std::size_t slot) const noexcept { return ids_[slot]; }

  // Any thread but the reader (it locks): the live slot of robot_id, if any.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view robot_id) const {
    const std::lock_guard lock(mutex_);
    return find_locked(robot_id);
  }

  // Writer threads: the robot's slot, claiming a free one on first sight; nullopt when the id
  // is empty or too long for the wire bound, or no slot is free (counted in refusals()).
  [[nodiscard]] std::optional<std::size_t> find_or_claim(std::string_view robot_id) {
    if (robot_id.empty() || robot_id.size() > RobotId::kCapacity) {
      return std::nullopt;
    }
    const std::lock_guard lock(mutex_);
    if (auto slot = find_locked(robot_id)) {
      return slot;
    }
    const std::size_t n = size_.load(std::memory_order_relaxed);
    std::size_t slot = n;
    for (std::size_t s = 0; s < n; ++s) {  // reuse a released slot before a new one
      if (!is_live(state(s))) {
        slot = s;
        break;
      }
    }
    if (slot == capacity_) {
      refusals_.fetch_add(1, std::memory_order_release);
      return std::nullopt;
    }
    ids_[slot].assign(robot_id);
    const std::uint32_t previous = states_[slot].load(std::memory_order_relaxed);
    states_[slot].store((previous | 1U) + 2U, std::memory_order_release);  // next generation
    if (slot == n) {
      size_.store(n + 1, std::memory_order_release);
    }
    return slot;
  }

  // The reader thread only: frees a live slot for the next new robot.
  void release(std::size_t slot) noexcept {
    const std::uint32_t s = states_[slot].load(std::memory_order_relaxed);
    states_[slot].store(s & ~1U, std::memory_order_release);
  }

  // Claims refused because every slot was live (monotonic).
  [[nodiscard]] std::uint64_t refusals() const noexcept {
    return refusals_.load(std::memory_order_acquire);
  }
  // Live slots now (any thread; a snapshot).
  [[nodiscard]] std::size_t live_count() const noexcept {
    std::size_t live_slots = 0;
    for (std::size_t s = 0; s < size(); ++s) {
      live_slots += is_live(state(s)) ? 1 : 0;
    }
    return live_slots;
  }

 private:
  [[nodiscard]] std::optional<std::size_t> find_locked(std::string_view robot_id) const noexcept {
    const std::size_t n = size_.load(std::memory_order_relaxed);
    for (std::size_t slot = 0; slot < n; ++slot) {
      if (is_live(state(slot)) && ids_[slot] == robot_id) {
        return slot;
      }
    }
    return std::nullopt;
  }

  std::size_t capacity_;
  std::unique_ptr<RobotId[]> ids_;  // written under mutex_, only while the slot is free
  std::unique_ptr<std::atomic<std::uint32_t>[]> states_;
  std::atomic<std::size_t> size_{0};
  std::atomic<std::uint64_t> refusals_{0};
  mutable std::mutex mutex_;
};

// One topic's newest sample per robot slot.
template <class Sample>
class LatestTable {
 public:
  explicit LatestTable(std::size_t capacity)
      : capacity_(capacity), values_(std::make_unique<LatestValue<Sample>[]>(capacity)) {}

  // Writer threads: fill(Sample&) writes the new sample in place (no 16 kB copy for sonar)
  // and returns false to discard it.
  template <class Fill>
  bool write(std::size_t slot, Fill&& fill) {
    const std::lock_guard lock(write_mutex_);
    LatestValue<Sample>& value = values_[slot];
    if (!fill(value.write_buffer())) {
      return false;
    }
    value.publish();
    return true;
  }

  // The reader thread: newest sample of the slot or nullptr; valid until the next call for it.
  [[nodiscard]] const Sample* latest(std::size_t slot) noexcept {
    return slot < capacity_ ? values_[slot].latest() : nullptr;
  }

 private:
  std::size_t capacity_;
  std::unique_ptr<LatestValue<Sample>[]> values_;
  std::mutex write_mutex_;
};

}  // namespace fuzzynav::server::transport
