// RobotShare (robot_share.hpp): the shard hash is 32-bit FNV-1a of the id's bytes, pinned to
// values computed independently, so that it cannot drift between builds, machines or backends:
//   python3 -c "h=2166136261
//   for b in 'robot1'.encode(): h=((h^b)*16777619)&0xffffffff
//   print(hex(h), h % 3)"
// ("", "a" and "foobar" are also the FNV authors' published test vectors.)
#include "server/transport/robot_share.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::transport {
namespace {

struct HashRow {
  const char* id;
  std::uint32_t hash;
  std::uint32_t mod3;
};

// From the python line above.
constexpr HashRow kHashes[] = {
    {"", 0x811c9dc5U, 1},
    {"a", 0xe40c292cU, 1},
    {"foobar", 0xbf9cf968U, 1},
    {"robot1", 0x57c906aaU, 2},
    {"robot2", 0x56c90517U, 0},
    {"robot3", 0x55c90384U, 1},
    {"robot4", 0x54c901f1U, 2},
    {"robot5", 0x53c9005eU, 0},
    {"robot6", 0x52c8fecbU, 1},
    {"ho_bot", 0x12c0008eU, 1},
    {"fleet-bot-17", 0xdfce01eeU, 2},
    {"r\xc3\xa9", 0xeaf08511U, 0},  // "ré" in UTF-8: bytes above 0x7f hash as unsigned
};

TEST(RobotShare, HashIsFnv1a32OfTheIdBytes) {
  for (const HashRow& row : kHashes) {
    EXPECT_EQ(fnv1a_32(row.id), row.hash) << row.id;
    EXPECT_EQ(fnv1a_32(row.id) % 3, row.mod3) << row.id;
  }
  static_assert(fnv1a_32("robot1") == 0x57c906aaU, "usable at compile time");
}

TEST(RobotShare, ShardsPartitionTheFleet) {
  const RobotShare shards[] = {RobotShare::shard(3, 0), RobotShare::shard(3, 1),
                               RobotShare::shard(3, 2)};
  for (const HashRow& row : kHashes) {
    for (std::uint32_t i = 0; i < 3; ++i) {
      EXPECT_EQ(shards[i].serves(row.id), row.mod3 == i) << row.id << " in shard " << i;
    }
  }
  // 1000 ids: each in exactly one shard, none left out.
  for (int n = 0; n < 1000; ++n) {
    const std::string id = "robot" + std::to_string(n);
    int owners = 0;
    for (const RobotShare& s : shards) {
      owners += s.serves(id) ? 1 : 0;
    }
    EXPECT_EQ(owners, 1) << id;
  }
}

TEST(RobotShare, DefaultAndOneShardServeEveryRobot) {
  const RobotShare every;
  EXPECT_TRUE(every.every_robot());
  EXPECT_TRUE(every.serves("robot1"));
  EXPECT_TRUE(every.serves("anything"));
  EXPECT_EQ(every.describe(), "every robot");
  const RobotShare one = RobotShare::shard(1, 0);
  EXPECT_TRUE(one.every_robot());
  EXPECT_EQ(one, every);
  EXPECT_TRUE(one.serves("robot2"));
}

TEST(RobotShare, ListedServesExactlyItsIds) {
  const RobotShare s = RobotShare::listed({"robot3", "robot1"});
  EXPECT_FALSE(s.every_robot());
  EXPECT_TRUE(s.serves("robot1"));
  EXPECT_TRUE(s.serves("robot3"));
  EXPECT_FALSE(s.serves("robot2"));
  EXPECT_FALSE(s.serves("robot"));
  EXPECT_FALSE(s.serves("robot10"));
  EXPECT_FALSE(s.serves(""));
  EXPECT_EQ(s.describe(), "robots robot1, robot3");
  EXPECT_EQ(RobotShare::listed({"solo"}).describe(), "robot solo");
  EXPECT_EQ(s, RobotShare::listed({"robot1", "robot3"}));  // the order does not matter
  EXPECT_FALSE(s == RobotShare::listed({"robot1"}));
}

TEST(RobotShare, DescribeNamesTheShardAndItsHash) {
  EXPECT_EQ(RobotShare::shard(3, 1).describe(), "shard 1 of 3 (FNV-1a 32 of the robot id mod 3)");
  EXPECT_FALSE(RobotShare::shard(3, 1) == RobotShare::shard(3, 2));
  EXPECT_FALSE(RobotShare::shard(3, 1) == RobotShare::shard(4, 1));
}

TEST(RobotShare, BadSharesThrow) {
  EXPECT_THROW((void)RobotShare::shard(0, 0), std::invalid_argument);
  EXPECT_THROW((void)RobotShare::shard(3, 3), std::invalid_argument);
  EXPECT_THROW((void)RobotShare::listed({}), std::invalid_argument);
  EXPECT_THROW((void)RobotShare::listed({"r1", "r1"}), std::invalid_argument);
  EXPECT_THROW((void)RobotShare::listed({"r1", ""}), std::invalid_argument);
}

TEST(RobotShare, ServesAllocatesNothing) {
  const RobotShare listed = RobotShare::listed({"robot1", "robot2", "robot3"});
  const RobotShare shard = RobotShare::shard(3, 2);
  const fuzzynav::testing::AllocationScope scope;
  int served = 0;
  for (const HashRow& row : kHashes) {
    served += listed.serves(row.id) ? 1 : 0;
    served += shard.serves(row.id) ? 1 : 0;
  }
  EXPECT_EQ(served, 3 + 3);  // robot1..3 listed; robot1, robot4 and fleet-bot-17 in shard 2
  EXPECT_EQ(scope.allocations(), 0U);
}

}  // namespace
}  // namespace fuzzynav::server::transport
