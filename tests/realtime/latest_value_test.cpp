// LatestValue (triple buffer) and LatestTable: the newest value wins, readers see whole values.
#include "server/realtime/latest_value.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::realtime {
namespace {

int value_or(const int* p, int fallback) {
  return p == nullptr ? fallback : *p;
}

struct Pair {
  std::uint64_t a = 0;
  std::uint64_t b = 0;  // always a * 3 when consistent
  std::array<std::uint64_t, 64> pad{};
};

TEST(LatestValue, EmptyUntilWrittenThenNewestWins) {
  LatestValue<int> v;
  EXPECT_EQ(v.latest(), nullptr);
  v.write_buffer() = 1;
  v.publish();
  v.write_buffer() = 2;
  v.publish();
  EXPECT_EQ(value_or(v.latest(), -1), 2);
  EXPECT_EQ(value_or(v.latest(), -1), 2);  // no new write: the last value stays
  v.write_buffer() = 3;
  v.publish();
  EXPECT_EQ(value_or(v.latest(), -1), 3);
  EXPECT_EQ(v.writes(), 3U);
}

TEST(LatestValue, ConcurrentReaderSeesOnlyWholeMonotonicSamples) {
  LatestValue<Pair> v;
  constexpr std::uint64_t kWrites = 200'000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      Pair& p = v.write_buffer();
      p.a = i;
      p.pad.fill(i);
      p.b = i * 3;
      v.publish();
    }
  });
  std::uint64_t last = 0;
  std::uint64_t reads = 0;
  while (last < kWrites && reads < 100'000'000) {
    ++reads;
    const Pair* p = v.latest();
    if (p == nullptr) {
      continue;
    }
    const Pair seen = *p;
    ASSERT_EQ(seen.b, seen.a * 3);
    ASSERT_EQ(seen.pad[63], seen.a);
    ASSERT_GE(seen.a, last);
    last = seen.a;
  }
  writer.join();
  const Pair* p = v.latest();
  EXPECT_EQ(p == nullptr ? 0 : p->a, kWrites);
}

TEST(LatestTable, DiscardedFillKeepsThePreviousSample) {
  LatestTable<int> t(2);
  EXPECT_EQ(t.latest(0), nullptr);
  EXPECT_TRUE(t.write(0, [](int& v) {
    v = 7;
    return true;
  }));
  EXPECT_FALSE(t.write(0, [](int& v) {
    v = 9;
    return false;
  }));
  EXPECT_EQ(value_or(t.latest(0), -1), 7);
  EXPECT_EQ(t.latest(1), nullptr);
  EXPECT_EQ(t.latest(5), nullptr);
}

}  // namespace
}  // namespace fuzzynav::server::realtime
