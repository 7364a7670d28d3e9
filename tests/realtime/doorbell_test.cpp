// Doorbell: marks, rings and an absolute-deadline park without lost wake-ups.
#include "server/realtime/doorbell.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <ctime>
#include <string>
#include <thread>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::realtime {
namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(Doorbell, MarksSlotsAndTakesThemOnce) {
  Doorbell bell(130);
  ASSERT_EQ(bell.words(), 3U);
  const std::uint32_t before = bell.rings();
  bell.ring(1, 10);
  bell.ring(65, 20);
  bell.ring(129, 30);
  bell.ring(500, 40);  // beyond the table: counted, no mark
  EXPECT_EQ(bell.rings() - before, 4U);
  EXPECT_EQ(bell.last_ring_ns(), 40);
  EXPECT_EQ(bell.take(0), std::uint64_t{1} << 1);
  EXPECT_EQ(bell.take(1), std::uint64_t{1} << 1);
  EXPECT_EQ(bell.take(2), std::uint64_t{1} << 1);
  EXPECT_EQ(bell.take(0), 0U);
}

TEST(Doorbell, WaitTimesOutAtTheAbsoluteDeadlineOrReturnsWhenRung) {
  Doorbell bell(4);
  const std::uint32_t seen = bell.rings();
  const std::int64_t deadline = monotonic_ns() + 20'000'000;
  EXPECT_FALSE(bell.wait(seen, deadline));
  EXPECT_GE(monotonic_ns(), deadline);
  bell.ring(0, 1);
  EXPECT_TRUE(bell.wait(seen, monotonic_ns() + 1'000'000'000));  // already rung: no park
}

TEST(Doorbell, EveryRingFromOtherThreadsWakesTheParkedWaiterAndNothingAllocates) {
  Doorbell bell(64);
  constexpr std::uint32_t kRings = 20'000;
  std::atomic<bool> go{false};
  auto ringer = [&](std::size_t slot) {
    while (!go.load()) {
    }
    for (std::uint32_t i = 0; i < kRings; ++i) {
      bell.ring(slot, static_cast<std::int64_t>(i));
    }
  };
  std::thread a(ringer, 3);
  std::thread b(ringer, 40);
  std::uint32_t served = bell.rings();
  std::uint64_t marks = 0;
  std::uint64_t wakes = 0;
  std::uint64_t allocations = 0;
  go.store(true);
  {
    const fuzzynav::testing::AllocationScope scope;
    // Never a lost wake-up: each wait has a 10 s deadline, far beyond the test's runtime, and
    // the loop ends only once every ring is served.
    while (served != 2 * kRings) {
      if (bell.wait(served, monotonic_ns() + 10'000'000'000)) {
        ++wakes;
      }
      served = bell.rings();
      marks |= bell.take(0);
    }
    allocations = scope.allocations();
  }
  a.join();
  b.join();
  EXPECT_EQ(allocations, 0U);
  EXPECT_GE(wakes, 1U);
  EXPECT_EQ(marks, (std::uint64_t{1} << 3) | (std::uint64_t{1} << 40));
}

}  // namespace
}  // namespace fuzzynav::server::realtime
