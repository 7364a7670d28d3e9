// The endpoint plan (endpoint_plan.hpp): every role's endpoints, with and without the per-robot
// binding, tested once for both backends.
#include "server/transport/endpoint_plan.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "server/transport/transport_options.hpp"

namespace fuzzynav::server::transport {
namespace {

// "topic writer|reader [partition] [#robot]" per endpoint, in plan order.
std::vector<std::string> describe(const EndpointPlan& plan) {
  std::vector<std::string> out;
  for (const Endpoint& e : plan.endpoints) {
    std::string d = std::string(to_string(e.topic)) +
                    (e.direction == Direction::kWriter ? " writer" : " reader");
    if (!e.partition.empty()) {
      d += " [" + e.partition + "]";
    }
    if (e.robot) {
      d += " #" + std::to_string(*e.robot);
    }
    out.push_back(d);
  }
  return out;
}

SecurityOptions bound(std::vector<std::string> robots, std::string partition = {}) {
  SecurityOptions s;
  s.enabled = true;
  s.bind_robots = true;
  s.robots = std::move(robots);
  s.partition = std::move(partition);
  return s;
}

using Lines = std::vector<std::string>;

// A viewer's plan: every topic has an endpoint, none of them a writer.
void expect_reads_every_topic_and_writes_none(const EndpointPlan& plan) {
  for (const Topic t : kTopics) {
    EXPECT_TRUE(plan.topics[index(t)]) << to_string(t);
    EXPECT_FALSE(plan.writer[index(t)].has_value()) << to_string(t);
    EXPECT_TRUE(plan.robot_writer[index(t)].empty()) << to_string(t);
  }
}

TEST(EndpointPlan, EachRoleWithoutTheBinding) {
  const EndpointPlan service = plan_endpoints(Role::kService, {});
  EXPECT_EQ(describe(service), (Lines{"sonar reader", "pose reader", "goal reader", "cmd writer",
                                      "status writer", "planner_debug writer"}));
  EXPECT_EQ(service.writer[index(Topic::kCommand)], 3U);
  EXPECT_EQ(service.writer[index(Topic::kStatus)], 4U);
  EXPECT_EQ(service.writer[index(Topic::kDebug)], 5U);
  EXPECT_FALSE(service.writer[index(Topic::kSonar)].has_value());
  EXPECT_TRUE(service.robot_writer[index(Topic::kCommand)].empty());
  EXPECT_EQ(describe(plan_endpoints(Role::kRobot, {})),
            (Lines{"sonar writer", "pose writer", "goal writer", "cmd reader"}));
  const EndpointPlan op = plan_endpoints(Role::kOperator, {});
  EXPECT_EQ(describe(op), (Lines{"goal writer", "status reader"}));
  EXPECT_FALSE(op.topics[index(Topic::kSonar)]);
  EXPECT_TRUE(op.topics[index(Topic::kStatus)]);
  EXPECT_FALSE(op.topics[index(Topic::kDebug)]);
}

TEST(EndpointPlan, TheViewerReadsEveryTopicAndWritesNothing) {
  const EndpointPlan viewer = plan_endpoints(Role::kViewer, {});
  EXPECT_EQ(describe(viewer), (Lines{"sonar reader", "pose reader", "goal reader", "cmd reader",
                                     "status reader", "planner_debug reader"}));
  expect_reads_every_topic_and_writes_none(viewer);
  EXPECT_TRUE(viewer.robots.empty());
  TransportOptions o;
  o.role = Role::kViewer;
  o.topic_prefix = "fleet";
  EXPECT_EQ(plan_endpoints(o).endpoints.back().name, "fleet/planner_debug");
}

TEST(EndpointPlan, TheServiceServesEachBoundRobotInItsOwnPartition) {
  const EndpointPlan plan = plan_endpoints(Role::kService, bound({"robot1", "robot2"}));
  EXPECT_EQ(
      describe(plan),
      (Lines{"planner_debug writer", "cmd writer [robot1] #0", "sonar reader [robot1] #0",
             "pose reader [robot1] #0", "goal reader [robot1] #0", "status writer [robot1] #0",
             "cmd writer [robot2] #1", "sonar reader [robot2] #1", "pose reader [robot2] #1",
             "goal reader [robot2] #1", "status writer [robot2] #1"}));
  EXPECT_EQ(plan.robots, (Lines{"robot1", "robot2"}));
  EXPECT_EQ(plan.robot_writer[index(Topic::kCommand)], (std::vector<std::size_t>{1, 6}));
  EXPECT_EQ(plan.robot_writer[index(Topic::kStatus)], (std::vector<std::size_t>{5, 10}));
  EXPECT_FALSE(plan.writer[index(Topic::kCommand)].has_value());
  EXPECT_FALSE(plan.writer[index(Topic::kStatus)].has_value());
  EXPECT_EQ(plan.writer[index(Topic::kDebug)], 0U);  // one shared writer, default partition
  EXPECT_TRUE(plan.topics[index(Topic::kSonar)]);
  EXPECT_TRUE(plan.topics[index(Topic::kGoal)]);
}

// With the binding an operator reaches only the robots it is bound to: per robot a goal writer
// and a status reader in that robot's partition, so a goal for another robot has no writer.
TEST(EndpointPlan, ABoundOperatorWritesGoalsAndReadsStatusPerRobot) {
  const EndpointPlan plan = plan_endpoints(Role::kOperator, bound({"robot2"}));
  EXPECT_EQ(describe(plan), (Lines{"goal writer [robot2] #0", "status reader [robot2] #0"}));
  EXPECT_EQ(plan.robots, (Lines{"robot2"}));
  EXPECT_EQ(plan.robot_writer[index(Topic::kGoal)], (std::vector<std::size_t>{0}));
  EXPECT_FALSE(plan.writer[index(Topic::kGoal)].has_value());
  EXPECT_FALSE(plan.topics[index(Topic::kSonar)]);
  EXPECT_FALSE(plan.topics[index(Topic::kDebug)]);
  try {
    (void)plan_endpoints(Role::kOperator, bound({}));
    ADD_FAILURE() << "a bound operator without robots was planned";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("operator needs the robot ids"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)plan_endpoints(Role::kOperator, bound({"robot*"})), TransportError);
  SecurityOptions off = bound({"robot2"});
  off.bind_robots = false;
  EXPECT_EQ(describe(plan_endpoints(Role::kOperator, off)),
            (Lines{"goal writer", "status reader"}));
}

// With the binding the viewer reads where the writers are: each listed robot's sonar, pose,
// commands, goals and status in that robot's partition (refusing foreign ids as the service
// does), planner_debug in the default partition. It must name the robots: each such reader
// takes one robot's ids.
TEST(EndpointPlan, ABoundViewerReadsEachListedRobotsPartition) {
  const EndpointPlan plan = plan_endpoints(Role::kViewer, bound({"robot1", "robot2"}));
  EXPECT_EQ(
      describe(plan),
      (Lines{"planner_debug reader", "cmd reader [robot1] #0", "sonar reader [robot1] #0",
             "pose reader [robot1] #0", "goal reader [robot1] #0", "status reader [robot1] #0",
             "cmd reader [robot2] #1", "sonar reader [robot2] #1", "pose reader [robot2] #1",
             "goal reader [robot2] #1", "status reader [robot2] #1"}));
  EXPECT_EQ(plan.robots, (Lines{"robot1", "robot2"}));
  expect_reads_every_topic_and_writes_none(plan);
  EXPECT_THROW((void)plan_endpoints(Role::kViewer, bound({})), TransportError);
  EXPECT_THROW((void)plan_endpoints(Role::kViewer, bound({"robot?"})), TransportError);
  SecurityOptions off = bound({});
  off.bind_robots = false;
  EXPECT_EQ(plan_endpoints(Role::kViewer, off).endpoints.size(), 6U);
}

// The ROS 2 profile has no planner_debug (the service writes none there) and no viewer.
TEST(EndpointPlan, TheRos2ProfileHasNoDebugTopicAndRefusesTheViewer) {
  TransportOptions o;
  o.profile = Profile::kRos2;
  o.ros2.namespaces = {"robot1"};
  const EndpointPlan service = plan_endpoints(o);
  EXPECT_FALSE(service.topics[index(Topic::kDebug)]);
  EXPECT_FALSE(service.writer[index(Topic::kDebug)].has_value());
  o.role = Role::kViewer;
  try {
    (void)plan_endpoints(o);
    ADD_FAILURE() << "a viewer in the ros2 profile was planned";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("the viewer needs dds.profile fuzzynav"),
              std::string::npos)
        << e.what();
  }
}

TEST(EndpointPlan, ABoundRobotPutsEveryEndpointInItsPartition) {
  EXPECT_EQ(describe(plan_endpoints(Role::kRobot, bound({}, "robot1"))),
            (Lines{"sonar writer [robot1]", "pose writer [robot1]", "goal writer [robot1]",
                   "cmd reader [robot1]"}));
  SecurityOptions off = bound({"robot1"});
  off.bind_robots = false;
  EXPECT_EQ(plan_endpoints(Role::kService, off).endpoints.size(), 6U);
}

TEST(EndpointPlan, PartitionsThatCannotNameOneRobotAreRefused) {
  EXPECT_THROW((void)plan_endpoints(Role::kService, bound({"robot*"})), TransportError);
  EXPECT_THROW((void)plan_endpoints(Role::kRobot, bound({}, "")), TransportError);
  EXPECT_THROW((void)plan_endpoints(Role::kService, bound({std::string(64, 'x')})), TransportError);
}

}  // namespace
}  // namespace fuzzynav::server::transport
