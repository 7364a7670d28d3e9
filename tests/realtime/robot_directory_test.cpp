// RobotDirectory and its IdIndex: claims, recycling with generations, O(1) refusal and lookup.
#include "server/realtime/robot_directory.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::realtime {
namespace {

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

TEST(RobotDirectory, ClaimLookupAndReleaseDoNotAllocateAndAFullTableRefusesAtOnce) {
  RobotDirectory d(4096);
  std::array<RobotId, 4096> ids;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ids[i].assign("robot" + std::to_string(i));
  }
  const fuzzynav::testing::AllocationScope scope;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ASSERT_EQ(d.find_or_claim(ids[i].view()), i);
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ASSERT_EQ(d.find_or_claim(ids[i].view()), i);  // found, not claimed again
  }
  for (int i = 0; i < 10'000; ++i) {  // a flood of newcomers: refused, nothing scanned
    ASSERT_FALSE(d.find_or_claim("newcomer").has_value());
  }
  d.release(17);
  EXPECT_EQ(d.find_or_claim("newcomer"), 17U);
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_EQ(d.refusals(), 10'000U);
}

TEST(IdIndex, FindsInsertsAndErasesThroughManyRebuilds) {
  IdIndex index(8);
  std::array<std::string, 8> held;
  std::array<bool, 8> used{};
  for (int round = 0; round < 20'000; ++round) {  // many times the table: tombstones rebuilt
    const std::size_t slot = static_cast<std::size_t>(round) % 8;
    if (used[slot]) {
      ASSERT_EQ(index.find(held[slot]), slot);
      index.erase(slot);
      ASSERT_FALSE(index.find(held[slot]).has_value());
    }
    held[slot] = "id" + std::to_string(round);
    index.insert(slot, held[slot]);
    used[slot] = true;
    ASSERT_TRUE(index.indexed(slot));
    ASSERT_EQ(index.id(slot).view(), held[slot]);
  }
  for (std::size_t slot = 0; slot < 8; ++slot) {
    EXPECT_EQ(index.find(held[slot]), slot);
  }
  EXPECT_FALSE(index.find("id-unknown").has_value());
}

}  // namespace
}  // namespace fuzzynav::server::realtime
