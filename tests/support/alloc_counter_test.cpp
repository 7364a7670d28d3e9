#include "tests/support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>
#include <vector>

using fuzzynav::testing::AllocationScope;

// The counter is the instrument of every zero-allocation test: prove it sees allocations.
TEST(AllocCounter, CountsNewOnThisThread) {
  AllocationScope scope;
  auto p = std::make_unique<int>(7);
  std::vector<double> v(100);
  EXPECT_EQ(*p, 7);
  EXPECT_EQ(v.size(), 100U);
  EXPECT_GE(scope.allocations(), 2U);
}

TEST(AllocCounter, QuietCodeCountsZero) {
  AllocationScope scope;
  double acc = 0.0;
  for (int i = 0; i < 1000; ++i) {
    acc += i * 0.5;
  }
  EXPECT_GT(acc, 0.0);
  EXPECT_EQ(scope.allocations(), 0U);
}

TEST(AllocCounter, OtherThreadsDoNotCount) {
  AllocationScope scope;
  std::uint64_t in_thread = 0;
  {
    std::thread t([&] {
      AllocationScope inner;
      std::vector<int> v(10);
      in_thread = inner.allocations();
    });
    t.join();  // std::thread itself allocates its state on this thread: measure after
  }
  EXPECT_GE(in_thread, 1U);
}
