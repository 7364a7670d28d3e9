// Counters: one snapshot type names the counters; adds from any thread, one plain snapshot.
#include "server/realtime/counters.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::realtime {
namespace {

struct Stats {
  std::uint64_t cycles = 0;
  std::uint64_t per_topic[3] = {};
  std::uint64_t active = 0;
};

TEST(Counters, AddsSetsAndSnapshotsNamedFieldsWithoutAllocating) {
  Counters<Stats> c;
  const fuzzynav::testing::AllocationScope scope;
  EXPECT_EQ(c.add(&Stats::cycles), 1U);
  EXPECT_EQ(c.add(&Stats::cycles, 4), 5U);
  c.add(&Stats::per_topic, 2, 7);
  c.set(&Stats::active, 3);
  c.set(&Stats::active, 2);
  const Stats s = c.snapshot();
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_EQ(s.cycles, 5U);
  EXPECT_EQ(s.per_topic[0], 0U);
  EXPECT_EQ(s.per_topic[1], 0U);
  EXPECT_EQ(s.per_topic[2], 7U);
  EXPECT_EQ(s.active, 2U);
  EXPECT_EQ(c.get(&Stats::cycles), 5U);
}

TEST(Counters, ConcurrentAddsAreNeverLost) {
  Counters<Stats> c;
  constexpr std::uint64_t kAdds = 100'000;
  auto adder = [&] {
    for (std::uint64_t i = 0; i < kAdds; ++i) {
      c.add(&Stats::cycles);
      c.add(&Stats::per_topic, 1);
    }
  };
  std::thread a(adder);
  std::thread b(adder);
  a.join();
  b.join();
  EXPECT_EQ(c.snapshot().cycles, 2 * kAdds);
  EXPECT_EQ(c.snapshot().per_topic[1], 2 * kAdds);
}

}  // namespace
}  // namespace fuzzynav::server::realtime
