#include "server/realtime/doorbell.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

namespace fuzzynav::server::realtime {

namespace {

long futex(std::atomic<std::uint32_t>& word, int op, std::uint32_t value,
           const timespec* timeout) noexcept {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), op, value, timeout, nullptr,
                 FUTEX_BITSET_MATCH_ANY);
}

}  // namespace

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

Doorbell::Doorbell(std::size_t capacity)
    : words_((capacity + 63) / 64),
      marks_(std::make_unique<std::atomic<std::uint64_t>[]>(words_ == 0 ? 1 : words_)) {}

bool Doorbell::ring(std::size_t slot, std::int64_t now_ns) noexcept {
  if (slot / 64 < words_) {
    marks_[slot / 64].fetch_or(std::uint64_t{1} << (slot % 64), std::memory_order_release);
  }
  last_ring_ns_.store(now_ns, std::memory_order_release);
  // seq_cst pairs with wait(): either the waiter sees the new count, or we see it parked.
  count_.fetch_add(1, std::memory_order_seq_cst);
  if (parked_.load(std::memory_order_seq_cst) != 0) {
    (void)futex(count_, FUTEX_WAKE_PRIVATE, 1, nullptr);
    return true;
  }
  return false;
}

bool Doorbell::wait(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  waits_.fetch_add(1, std::memory_order_release);  // the previous cycle is over
  parked_.store(1, std::memory_order_seq_cst);
  while (count_.load(std::memory_order_seq_cst) == seen) {
    // FUTEX_WAIT_BITSET: an absolute CLOCK_MONOTONIC timeout; the kernel re-checks the count.
    if (futex(count_, FUTEX_WAIT_BITSET_PRIVATE, seen, &deadline) != 0 && errno == ETIMEDOUT) {
      break;
    }
  }
  parked_.store(0, std::memory_order_relaxed);
  return count_.load(std::memory_order_acquire) != seen;
}

}  // namespace fuzzynav::server::realtime
