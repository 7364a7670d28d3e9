// SpscQueue: FIFO, bounded, lock-free and allocation-free.
#include "server/realtime/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::realtime {
namespace {

TEST(SpscQueue, FifoAndRefusesWhenFull) {
  SpscQueue<int> q(3);
  EXPECT_TRUE(q.push(1));
  EXPECT_TRUE(q.push(2));
  EXPECT_TRUE(q.push(3));
  EXPECT_FALSE(q.push(4));
  int out = 0;
  ASSERT_TRUE(q.pop(out));
  EXPECT_EQ(out, 1);
  EXPECT_TRUE(q.push(5));
  for (int expected : {2, 3, 5}) {
    ASSERT_TRUE(q.pop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(q.pop(out));
  EXPECT_TRUE(q.empty());
}

TEST(SpscQueue, ConcurrentProducerConsumerKeepsOrder) {
  SpscQueue<std::uint64_t> q(16);
  constexpr std::uint64_t kItems = 100'000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (q.push(i)) {
        ++i;
      } else {
        std::this_thread::yield();  // 2 shared cores: let the consumer run
      }
    }
  });
  std::uint64_t next = 0;
  std::uint64_t value = 0;
  while (next < kItems) {
    if (q.pop(value)) {
      ASSERT_EQ(value, next);
      ++next;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
}

TEST(SpscQueue, PushAndPopDoNotAllocate) {
  using Big = std::array<double, 2048>;  // as large as a sonar sample
  SpscQueue<Big> q(4);
  Big s{};
  const fuzzynav::testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(q.push(s));
    ASSERT_TRUE(q.pop(s));
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

}  // namespace
}  // namespace fuzzynav::server::realtime
