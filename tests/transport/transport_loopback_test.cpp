// Two transports in one process over loopback DDS: robot -> service inputs, service -> robot
// commands, the XML profiles, and the counters. Every wait is bounded.
#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <functional>
#include <thread>

#include "server/transport/config_search.hpp"
#include "server/transport/transport.hpp"
#include "tests/support/domain_ids.hpp"
#include "tests/support/wait_until.hpp"

namespace fuzzynav::server::transport {
namespace {

using fuzzynav::testing::wait_until;

TransportOptions options_for(Role role, int domain) {
  TransportOptions o;
  o.backend = "fastdds";
  o.domain_id = domain;
  o.role = role;
  o.qos_file = default_qos_file("fastdds");
  o.participant_name = std::string("test_") + std::string(to_string(role));
  o.max_robots = 4;
  return o;
}

TEST(TransportLoopback, RobotInputsReachTheServiceAndCommandsComeBack) {
  constexpr int kDomain = fuzzynav::testing::domains::kTransportLoopback[0];
  auto service = make_transport(options_for(Role::kService, kDomain));
  auto robot = make_transport(options_for(Role::kRobot, kDomain));
  service->start();
  robot->start();
  ASSERT_TRUE(wait_until(
      [&] { return robot->matched(Topic::kSonar) > 0 && robot->matched(Topic::kCommand) > 0; },
      std::chrono::seconds(10)))
      << "no discovery over loopback";

  SonarSample scan;
  scan.robot_id = "r7";
  scan.seq = 42;
  scan.stamp_ns = 123;
  scan.reading_count = 3;
  scan.readings[2].range_m = 1.25;
  scan.readings[2].valid = true;
  PoseSample pose;
  pose.robot_id = "r7";
  pose.seq = 5;
  pose.pose = {1.0, 2.0, 0.5};
  GoalSample goal;
  goal.robot_id = "r7";
  goal.goal = {4.0, 5.0, 0.3, true};

  const SonarSample* got = nullptr;
  const PoseSample* got_pose = nullptr;
  const GoalSample* got_goal = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        EXPECT_TRUE(robot->outbox().publish(scan));
        EXPECT_TRUE(robot->outbox().publish(pose));
        EXPECT_TRUE(robot->outbox().publish(goal));
        const auto slot = service->inbox().robots().find("r7");
        if (!slot) {
          return false;
        }
        got = service->inbox().latest_sonar(*slot);
        got_pose = service->inbox().latest_pose(*slot);
        got_goal = service->inbox().latest_goal(*slot);
        return got != nullptr && got_pose != nullptr && got_goal != nullptr;
      },
      std::chrono::seconds(10)));
  EXPECT_EQ(got->seq, 42U);
  EXPECT_EQ(got->stamp_ns, 123);
  EXPECT_EQ(got->reading_count, 3U);
  EXPECT_EQ(got->received_count, 3U);
  EXPECT_DOUBLE_EQ(got->readings[2].range_m, 1.25);
  EXPECT_TRUE(got->readings[2].valid);
  EXPECT_GT(got->receive_ns, 0);
  EXPECT_DOUBLE_EQ(got_pose->pose.y_m, 2.0);
  EXPECT_DOUBLE_EQ(got_goal->goal.tolerance_m, 0.3);
  EXPECT_TRUE(got_goal->goal.active);

  CommandSample cmd;
  cmd.robot_id = "r7";
  cmd.seq = 9;
  cmd.command = {0.4, -0.2, -0.1};
  cmd.sonar_seq = 42;
  cmd.state = RobotState::kActive;
  cmd.safe_stop = false;
  const CommandSample* got_cmd = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        EXPECT_TRUE(service->outbox().publish(cmd));
        const auto slot = robot->inbox().robots().find("r7");
        got_cmd = slot ? robot->inbox().latest_command(*slot) : nullptr;
        return got_cmd != nullptr;
      },
      std::chrono::seconds(10)));
  EXPECT_DOUBLE_EQ(got_cmd->command.linear_mps, 0.4);
  EXPECT_EQ(got_cmd->sonar_seq, 42U);
  EXPECT_EQ(got_cmd->state, RobotState::kActive);
  EXPECT_FALSE(got_cmd->safe_stop);

  // `published` counts after the write: read it once the outbox has drained.
  ASSERT_TRUE(
      wait_until([&] { return service->outbox().empty(); }, std::chrono::milliseconds(5000)));
  const EventCounters c = service->counters();
  EXPECT_GE(c.received[static_cast<std::size_t>(Topic::kSonar)], 1U);
  EXPECT_GE(c.published[static_cast<std::size_t>(Topic::kCommand)], 1U);
  // The service does not publish sonar: refused and counted, never sent.
  EXPECT_FALSE(service->outbox().publish(scan));
  EXPECT_EQ(service->counters().outbox_dropped[static_cast<std::size_t>(Topic::kSonar)], 1U);
  robot->stop();
  service->stop();
}

TEST(TransportLoopback, TheFirstParticipantOfAProcessRunsOnTheXmlProfile) {
  constexpr int kDomain = fuzzynav::testing::domains::kTransportLoopback[2];
  auto t = make_transport(options_for(Role::kOperator, kDomain));
  t->start();
  namespace dds = eprosima::fastdds::dds;
  const dds::DomainParticipant* p =
      dds::DomainParticipantFactory::get_instance()->lookup_participant(kDomain);
  ASSERT_NE(p, nullptr);
  // The profile's unicast discovery (initial peers on 127.0.0.1) and its own transports.
  EXPECT_FALSE(p->get_qos().wire_protocol().builtin.initialPeersList.empty());
  EXPECT_FALSE(p->get_qos().transport().use_builtin_transports);
  EXPECT_EQ(p->get_qos().name().to_string(), "test_operator");
  t->stop();
}

TEST(TransportLoopback, MissingProfileFileIsAClearError) {
  TransportOptions o = options_for(Role::kService, 152);
  o.qos_file = "/nonexistent/profiles.xml";
  auto t = make_transport(o);
  try {
    t->start();
    FAIL() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fuzzynav::server::transport
