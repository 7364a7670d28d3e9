// The inbox (inbox.hpp), no DDS: a delivery finds or claims the robot's slot, lands in the
// table of its topic and rings for sonar; refusals and unusable samples are counted; only the
// tables of the topics the role reads exist; delivering and reading do not allocate.
#include "server/transport/inbox.hpp"

#include <gtest/gtest.h>

#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::server::transport {
namespace {

template <class Sample>
auto with_seq(std::uint64_t seq) {
  return [seq](Sample& s) {
    s.seq = seq;
    return true;
  };
}

TEST(Inbox, DeliveriesLandInTheirRobotsSlotAndScansRingTheDoorbell) {
  realtime::Counters<EventCounters> counters;
  Inbox inbox(Role::kService, 2, counters);
  const std::uint32_t rings = inbox.sonar_doorbell().rings();
  {
    const fuzzynav::testing::AllocationScope scope;
    EXPECT_EQ(inbox.deliver<SonarSample>("a", with_seq<SonarSample>(1)), 0U);
    EXPECT_EQ(inbox.deliver<PoseSample>("b", with_seq<PoseSample>(2)), 1U);
    EXPECT_EQ(inbox.deliver<GoalSample>("a", with_seq<GoalSample>(3)), 0U);
    EXPECT_FALSE(inbox.deliver<SonarSample>("c", with_seq<SonarSample>(4)).has_value());  // full
    EXPECT_FALSE(inbox.deliver<PoseSample>("a", [](PoseSample&) { return false; }).has_value());
    const SonarSample* sonar = inbox.latest_sonar(0);
    const PoseSample* pose = inbox.latest_pose(1);
    const GoalSample* goal = inbox.latest_goal(0);
    ASSERT_TRUE(sonar != nullptr && pose != nullptr && goal != nullptr);
    EXPECT_EQ(sonar->seq, 1U);
    EXPECT_EQ(sonar->robot_id.view(), "a");
    EXPECT_GT(sonar->receive_ns, 0);
    EXPECT_EQ(pose->seq, 2U);
    EXPECT_EQ(goal->seq, 3U);
    EXPECT_EQ(inbox.latest_pose(0), nullptr);  // the discarded pose never landed
    EXPECT_EQ(scope.allocations(), 0U);
  }
  EXPECT_EQ(inbox.sonar_doorbell().rings() - rings, 1U);
  EXPECT_EQ(inbox.sonar_doorbell().take(0), 1U);
  const EventCounters c = counters.snapshot();
  EXPECT_EQ(c.received[index(Topic::kSonar)], 1U);
  EXPECT_EQ(c.received[index(Topic::kPose)], 2U);
  EXPECT_EQ(c.robots_rejected, 1U);
  EXPECT_EQ(c.invalid_wire, 1U);
}

TEST(Inbox, OnlyTheTablesOfTheTopicsTheRoleReadsHoldSamples) {
  realtime::Counters<EventCounters> counters;
  Inbox robot(Role::kRobot, 2, counters);
  EXPECT_TRUE(robot.deliver<CommandSample>("r1", with_seq<CommandSample>(1)).has_value());
  EXPECT_NE(robot.latest_command(0), nullptr);
  EXPECT_FALSE(robot.deliver<SonarSample>("r1", with_seq<SonarSample>(1)).has_value());
  EXPECT_EQ(robot.latest_sonar(0), nullptr);
  EXPECT_EQ(robot.sonar_doorbell().words(), 0U);
}

}  // namespace
}  // namespace fuzzynav::server::transport
