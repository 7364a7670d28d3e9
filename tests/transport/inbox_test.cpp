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

// A viewer reads every topic: each table holds samples, scans ring (nobody parks on the
// doorbell of a viewer, but it is there); the service reads no debug samples.
TEST(Inbox, AViewerReadsEveryTopic) {
  realtime::Counters<EventCounters> counters;
  Inbox viewer(Role::kViewer, 2, counters);
  {
    const fuzzynav::testing::AllocationScope scope;
    EXPECT_EQ(viewer.deliver<SonarSample>("r1", with_seq<SonarSample>(1)), 0U);
    EXPECT_EQ(viewer.deliver<PoseSample>("r1", with_seq<PoseSample>(2)), 0U);
    EXPECT_EQ(viewer.deliver<GoalSample>("r1", with_seq<GoalSample>(3)), 0U);
    EXPECT_EQ(viewer.deliver<CommandSample>("r1", with_seq<CommandSample>(4)), 0U);
    EXPECT_EQ(viewer.deliver<StatusSample>("r1", with_seq<StatusSample>(5)), 0U);
    EXPECT_EQ(viewer.deliver<DebugSample>("r2", with_seq<DebugSample>(6)), 1U);
    EXPECT_EQ(scope.allocations(), 0U);
  }
  const SonarSample* sonar = viewer.latest_sonar(0);
  const PoseSample* pose = viewer.latest_pose(0);
  const GoalSample* goal = viewer.latest_goal(0);
  const CommandSample* command = viewer.latest_command(0);
  const StatusSample* status = viewer.latest_status(0);
  ASSERT_TRUE(sonar != nullptr && pose != nullptr && goal != nullptr && command != nullptr &&
              status != nullptr);
  EXPECT_EQ(sonar->seq, 1U);
  EXPECT_EQ(pose->seq, 2U);
  EXPECT_EQ(goal->seq, 3U);
  EXPECT_EQ(command->seq, 4U);
  EXPECT_EQ(status->seq, 5U);
  const DebugSample* debug = viewer.latest_debug(1);
  ASSERT_NE(debug, nullptr);
  EXPECT_EQ(debug->seq, 6U);
  EXPECT_EQ(debug->robot_id.view(), "r2");
  EXPECT_EQ(viewer.latest_debug(0), nullptr);
  EXPECT_EQ(viewer.sonar_doorbell().take(0), 1U);
  EXPECT_EQ(counters.snapshot().received[index(Topic::kDebug)], 1U);

  Inbox service(Role::kService, 2, counters);
  EXPECT_FALSE(service.deliver<DebugSample>("r1", with_seq<DebugSample>(1)).has_value());
  EXPECT_EQ(service.latest_debug(0), nullptr);
}

// A daemon of a split fleet (RobotShare): another shard's robot takes no slot, not even when
// slots are free, and its samples are counted, not received; the share's robots fill the
// table as before. robot1 and robot4 hash to shard 2 of 3, robot2 to shard 0
// (robot_share_test.cpp).
TEST(Inbox, ARobotOutsideTheShareTakesNoSlot) {
  realtime::Counters<EventCounters> counters;
  Inbox inbox(Role::kService, 2, counters, RobotShare::shard(3, 2));
  {
    const fuzzynav::testing::AllocationScope scope;
    EXPECT_FALSE(inbox.deliver<SonarSample>("robot2", with_seq<SonarSample>(1)).has_value());
    EXPECT_FALSE(inbox.deliver<GoalSample>("robot2", with_seq<GoalSample>(2)).has_value());
    EXPECT_EQ(inbox.deliver<SonarSample>("robot1", with_seq<SonarSample>(3)), 0U);
    EXPECT_EQ(inbox.deliver<PoseSample>("robot4", with_seq<PoseSample>(4)), 1U);
    EXPECT_EQ(scope.allocations(), 0U);
  }
  EXPECT_EQ(inbox.robots().size(), 2U);
  EXPECT_EQ(inbox.robots().id(0).view(), "robot1");
  EXPECT_EQ(inbox.robots().id(1).view(), "robot4");
  EXPECT_FALSE(inbox.robots().find("robot2").has_value());
  EXPECT_EQ(inbox.sonar_doorbell().take(0), 1U);  // only robot1's scan rang
  const EventCounters c = counters.snapshot();
  EXPECT_EQ(c.outside_share, 2U);
  EXPECT_EQ(c.received[index(Topic::kSonar)], 1U);
  EXPECT_EQ(c.received[index(Topic::kGoal)], 0U);
  EXPECT_EQ(c.robots_rejected, 0U);

  Inbox listed(Role::kService, 4, counters, RobotShare::listed({"robot2"}));
  EXPECT_FALSE(listed.deliver<SonarSample>("robot1", with_seq<SonarSample>(1)).has_value());
  EXPECT_EQ(listed.deliver<SonarSample>("robot2", with_seq<SonarSample>(1)), 0U);
  EXPECT_EQ(counters.snapshot().outside_share, 3U);
}

}  // namespace
}  // namespace fuzzynav::server::transport
