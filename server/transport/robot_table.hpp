#pragma once
// Fixed-capacity per-robot tables. A robot gets a slot with its first sample (claimed by a
// writer thread); slot ids never move, so the reader scans [0, size()) without locks. Writers
// (DDS listener threads, never real-time) serialise on a mutex; the one reader thread does not.
#include <atomic>
#include <cstddef>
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
      : capacity_(capacity), ids_(std::make_unique<RobotId[]>(capacity)) {}

  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  // Any thread: slots below size() are claimed and their ids never change.
  [[nodiscard]] std::size_t size() const noexcept { return size_.load(std::memory_order_acquire); }
  [[nodiscard]] const RobotId& id(std::size_t slot) const noexcept { return ids_[slot]; }

  // Any thread; linear in the number of robots.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view robot_id) const noexcept {
    const std::size_t n = size();
    for (std::size_t slot = 0; slot < n; ++slot) {
      if (ids_[slot] == robot_id) {
        return slot;
      }
    }
    return std::nullopt;
  }

  // Writer threads: the robot's slot, claiming one on first sight; nullopt when the table is
  // full or the id is empty or too long for the wire bound.
  [[nodiscard]] std::optional<std::size_t> find_or_claim(std::string_view robot_id) {
    if (robot_id.empty() || robot_id.size() > RobotId::kCapacity) {
      return std::nullopt;
    }
    if (auto slot = find(robot_id)) {
      return slot;
    }
    const std::lock_guard lock(claim_mutex_);
    if (auto slot = find(robot_id)) {
      return slot;
    }
    const std::size_t n = size_.load(std::memory_order_relaxed);
    if (n == capacity_) {
      return std::nullopt;
    }
    ids_[n].assign(robot_id);
    size_.store(n + 1, std::memory_order_release);
    return n;
  }

 private:
  std::size_t capacity_;
  std::unique_ptr<RobotId[]> ids_;
  std::atomic<std::size_t> size_{0};
  std::mutex claim_mutex_;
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
