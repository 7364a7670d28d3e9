// The lock-free hand-offs between DDS threads and the control thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <ctime>
#include <string>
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

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(SonarDoorbell, MarksSlotsAndTakesThemOnce) {
  SonarDoorbell bell(130);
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

TEST(SonarDoorbell, WaitTimesOutAtTheAbsoluteDeadlineOrReturnsWhenRung) {
  SonarDoorbell bell(4);
  const std::uint32_t seen = bell.rings();
  const std::int64_t deadline = monotonic_ns() + 20'000'000;
  EXPECT_FALSE(bell.wait(seen, deadline));
  EXPECT_GE(monotonic_ns(), deadline);
  bell.ring(0, 1);
  EXPECT_TRUE(bell.wait(seen, monotonic_ns() + 1'000'000'000));  // already rung: no park
}

TEST(SonarDoorbell, EveryRingFromOtherThreadsWakesTheParkedWaiterAndNothingAllocates) {
  SonarDoorbell bell(64);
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

TEST(RobotDirectory, ReleasedSlotsAreReusedWithANewGenerationAndRefusalsCounted) {
  RobotDirectory d(2);
  EXPECT_EQ(d.find_or_claim("r1"), 0U);
  EXPECT_EQ(d.find_or_claim("r2"), 1U);
  const std::uint32_t first = d.state(0);
  EXPECT_TRUE(RobotDirectory::is_live(first));
  EXPECT_FALSE(d.find_or_claim("r3").has_value());
  EXPECT_EQ(d.refusals(), 1U);
  d.release(0);
  EXPECT_FALSE(d.live(0));
  EXPECT_FALSE(d.find("r1").has_value());  // a released robot is unknown
  EXPECT_EQ(d.live_count(), 1U);
  EXPECT_EQ(d.find_or_claim("r3"), 0U);
  EXPECT_NE(d.state(0), first);  // a new owner: a new generation
  EXPECT_TRUE(d.live(0));
  EXPECT_EQ(d.id(0).view(), "r3");
  EXPECT_EQ(d.size(), 2U);
  EXPECT_EQ(d.find_or_claim("r1"), std::nullopt);  // full again
  EXPECT_EQ(d.refusals(), 2U);
}

TEST(RobotDirectory, TenThousandIdsThroughTwoSlotsWhileAReaderReleasesThem) {
  RobotDirectory d(2);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 0; i < 10'000; ++i) {
      while (!d.find_or_claim("id" + std::to_string(i)).has_value()) {
        std::this_thread::yield();
      }
    }
    done.store(true);
  });
  std::uint64_t released = 0;
  while (!done.load()) {  // the reader: releases every live slot it sees, checking its id
    for (std::size_t s = 0; s < d.size(); ++s) {
      if (d.live(s)) {
        EXPECT_EQ(d.id(s).view().substr(0, 2), "id");
        d.release(s);
        ++released;
      }
    }
  }
  writer.join();
  EXPECT_GE(released, 9'998U);
  EXPECT_LE(d.size(), 2U);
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
