#pragma once
// The robots a process knows, one slot each, slots [0, capacity). A robot gets a slot with its
// first sample (claimed by a writer thread, a DDS listener); the one reader thread (the control
// thread) reads slot states without locks. Slots are recycled: only the reader releases one
// (an expired or evicted robot), and a writer claims only free slots, so a slot's id never
// changes while it is live and the reader never sees a half-written one. Writers serialise on
// a mutex (they are not real-time); their lookup is O(1) through an IdIndex, and a claim with
// every slot live is refused in O(1), so a flood of unknown ids costs no scan.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>

#include "server/realtime/id_index.hpp"

namespace fuzzynav::server::realtime {

class RobotDirectory {
 public:
  explicit RobotDirectory(std::size_t capacity)
      : capacity_(capacity),
        index_(capacity),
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
  // Stable while the slot is live: for the reader thread, and for any thread of a process
  // whose slots are never released (robot and operator roles).
  [[nodiscard]] const RobotId& id(std::size_t slot) const noexcept { return index_.id(slot); }

  // Any thread but the reader (it locks): the live slot of robot_id, if any.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view robot_id) const {
    const std::lock_guard lock(mutex_);
    const auto slot = index_.find(robot_id);
    return slot && live(*slot) ? slot : std::nullopt;
  }

  // Writer threads: the robot's slot, claiming a free one on first sight (a released slot
  // before a never-used one); nullopt when the id is empty or too long for the wire bound, or
  // no slot is free (counted in refusals()).
  [[nodiscard]] std::optional<std::size_t> find_or_claim(std::string_view robot_id) {
    if (robot_id.empty() || robot_id.size() > RobotId::kCapacity) {
      return std::nullopt;
    }
    const std::lock_guard lock(mutex_);
    if (const auto slot = index_.find(robot_id)) {
      if (live(*slot)) {
        return slot;
      }
      index_.erase(*slot);  // released since: the id is claimed afresh below
    }
    const auto slot = free_slot_locked();
    if (!slot) {
      refusals_.fetch_add(1, std::memory_order_release);
      return std::nullopt;
    }
    index_.erase(*slot);  // the previous owner's entry
    index_.insert(*slot, robot_id);
    const std::uint32_t previous = states_[*slot].load(std::memory_order_relaxed);
    states_[*slot].store((previous | 1U) + 2U, std::memory_order_release);  // next generation
    // A never-used slot joins [0, size()) only now, its id and state written: a thread that
    // walks the slots below size() never meets an id being written.
    if (*slot == size_.load(std::memory_order_relaxed)) {
      size_.store(*slot + 1, std::memory_order_release);
    }
    return slot;
  }

  // The reader thread only: frees a live slot for the next new robot.
  void release(std::size_t slot) noexcept {
    const std::uint32_t s = states_[slot].load(std::memory_order_relaxed);
    if (is_live(s)) {
      states_[slot].store(s & ~1U, std::memory_order_release);
      released_.fetch_add(1, std::memory_order_release);
    }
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
  // A released slot if any (released_ - reused_ of them exist: found by a next-fit scan that
  // ends at one), else the next never-used slot, else nullopt.
  std::optional<std::size_t> free_slot_locked() noexcept {
    const std::size_t n = size_.load(std::memory_order_relaxed);
    if (released_.load(std::memory_order_acquire) != reused_) {
      for (std::size_t k = 0; k < n; ++k, cursor_ = cursor_ + 1 < n ? cursor_ + 1 : 0) {
        if (!live(cursor_)) {
          ++reused_;
          return cursor_;
        }
      }
    }
    if (n == capacity_) {
      return std::nullopt;
    }
    return n;  // find_or_claim moves size_ on once the slot is written
  }

  std::size_t capacity_;
  IdIndex index_;  // written under mutex_; ids are written only while their slot is free
  std::unique_ptr<std::atomic<std::uint32_t>[]> states_;
  std::atomic<std::size_t> size_{0};
  std::atomic<std::uint64_t> refusals_{0};
  std::atomic<std::uint64_t> released_{0};  // by the reader
  std::uint64_t reused_ = 0;                // released slots claimed again (under mutex_)
  std::size_t cursor_ = 0;                  // next-fit scan position (under mutex_)
  mutable std::mutex mutex_;
};

}  // namespace fuzzynav::server::realtime
