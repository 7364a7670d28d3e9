// The lock-free hand-offs between DDS threads and the control thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "server/transport/latest_value.hpp"
#include "server/transport/robot_table.hpp"
#include "server/transport/spsc_queue.hpp"
#include "server/transport/transport.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::transport {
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
  SpscQueue<SonarSample> q(4);
  SonarSample s;
  const testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(q.push(s));
    ASSERT_TRUE(q.pop(s));
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

TEST(RobotDirectory, ClaimsOnceRejectsWhenFullOrBadId) {
  RobotDirectory d(2);
  EXPECT_EQ(d.find_or_claim("r1"), 0U);
  EXPECT_EQ(d.find_or_claim("r2"), 1U);
  EXPECT_EQ(d.find_or_claim("r1"), 0U);
  EXPECT_FALSE(d.find_or_claim("r3").has_value());
  EXPECT_FALSE(d.find_or_claim("").has_value());
  EXPECT_EQ(d.size(), 2U);
  EXPECT_EQ(d.id(1).view(), "r2");
  EXPECT_EQ(d.find("r2"), 1U);
  EXPECT_FALSE(d.find("r3").has_value());
  RobotDirectory big(1);
  EXPECT_FALSE(big.find_or_claim(std::string(RobotId::kCapacity + 1, 'x')).has_value());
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

TEST(MakeTransport, UnknownBackendIsAClearError) {
  TransportOptions o;
  o.backend = "zeromq";
  try {
    (void)make_transport(o);
    FAIL() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown transport backend 'zeromq'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fuzzynav::server::transport
