#pragma once
// Arrivals for an event-triggered control loop. A writer thread (a DDS listener) marks the
// robot's slot and rings (an atomic add, plus a futex wake only while the control thread is
// parked); the control thread parks on the ring counter with an absolute CLOCK_MONOTONIC
// deadline, then takes the marks. No lock, no allocation on either side.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace fuzzynav::server::realtime {

class Doorbell {
 public:
  // Marks for slots [0, capacity).
  explicit Doorbell(std::size_t capacity);

  // --- writer threads ---
  // True when the control thread was parked in wait() (an event-triggered loop, idle): it is
  // woken and will cycle; wait_generation() moves when it parks again after that cycle.
  bool ring(std::size_t slot, std::int64_t now_ns) noexcept;
  // Whether the control thread is parked in wait() now (only an event-triggered loop parks).
  [[nodiscard]] bool parked() const noexcept {
    return parked_.load(std::memory_order_seq_cst) != 0;
  }
  // Bumped each time the control thread enters wait(): its previous cycle has ended, and
  // everything that cycle published is queued.
  [[nodiscard]] std::uint32_t wait_generation() const noexcept {
    return waits_.load(std::memory_order_acquire);
  }

  // --- the control thread ---
  // Monotonic ring count (wraps); a mark is set before the count moves, so marks taken after
  // reading the count include every ring it counts.
  [[nodiscard]] std::uint32_t rings() const noexcept {
    return count_.load(std::memory_order_acquire);
  }
  // CLOCK_MONOTONIC time of the newest ring (0: none yet).
  [[nodiscard]] std::int64_t last_ring_ns() const noexcept {
    return last_ring_ns_.load(std::memory_order_acquire);
  }
  // Parks until rings() != seen or CLOCK_MONOTONIC reaches deadline_ns; true when rung.
  bool wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept;
  // The slots marked in 64-slot word `word` since its last take, cleared (bit i: slot 64w + i).
  [[nodiscard]] std::uint64_t take(std::size_t word) noexcept {
    return marks_[word].exchange(0, std::memory_order_acq_rel);
  }
  [[nodiscard]] std::size_t words() const noexcept { return words_; }

 private:
  std::size_t words_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> marks_;
  alignas(64) std::atomic<std::uint32_t> count_{0};
  std::atomic<std::uint32_t> parked_{0};
  std::atomic<std::uint32_t> waits_{0};
  std::atomic<std::int64_t> last_ring_ns_{0};
};

// CLOCK_MONOTONIC in ns.
[[nodiscard]] std::int64_t monotonic_now_ns() noexcept;

// A pause instruction for a bounded spin.
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace fuzzynav::server::realtime
