// Every pairing of the two transport backends over loopback DDS, in one process: a robot and
// an operator of one vendor against a service of the other (or the same). Inputs flow robot ->
// service, commands service -> robot, statuses service -> operator; keys are robot ids; the
// goal is transient local across vendors; deadline events fire on both sides.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <ostream>
#include <string>

#include "server/transport/transport.hpp"
#include "tests/interop/interop_support.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::interop {
namespace {

namespace tr = server::transport;
using tr::Topic;

constexpr auto kDiscovery = std::chrono::seconds(15);
constexpr auto kDelivery = std::chrono::seconds(10);

// Publishes again only once the previous samples left the outbox: the polling loops below can
// outpace the publisher thread (TSan, a loaded machine), and a full outbox refuses by design.
template <class... Samples>
void publish_when_drained(tr::Transport& t, const Samples&... samples) {
  if (t.outbox().empty()) {
    ([&] { EXPECT_TRUE(t.outbox().publish(samples)); }(), ...);
  }
}

// A full-size scan (the IDL bound): 16 kB on the wire, fragmented by both vendors.
tr::SonarSample full_scan(const std::string& robot_id) {
  tr::SonarSample s;
  s.robot_id.assign(robot_id);
  s.seq = 42;
  s.stamp_ns = 1'234'567'890'123;
  s.reading_count = static_cast<std::uint32_t>(core::kMaxReadings);
  for (std::size_t i = 0; i < core::kMaxReadings; ++i) {
    auto& r = s.readings[i];
    r.bearing_rad = -M_PI + 2.0 * M_PI * static_cast<double>(i) / core::kMaxReadings;
    r.mount_x_m = 0.1;
    r.mount_y_m = -0.05;
    r.range_m = 0.5 + 0.01 * static_cast<double>(i);
    r.min_range_m = 0.02;
    r.max_range_m = 5.0;
    r.cone_width_rad = 0.26;
    r.valid = (i % 7) != 0;
  }
  return s;
}

class TransportInterop : public ::testing::TestWithParam<Pairing> {};

TEST_P(TransportInterop, InputsCommandsAndStatusCrossVendors) {
  const Pairing& p = GetParam();
  const std::string id = unique_robot_id("robot-" + p.robot_backend);
  auto robot = tr::make_transport(options_for(p.robot_backend, Role::kRobot, p.domain));
  auto op = tr::make_transport(options_for(p.robot_backend, Role::kOperator, p.domain));
  robot->start();
  op->start();
  // The goal goes out before any service exists: transient local must deliver it late.
  tr::GoalSample goal;
  goal.robot_id.assign(id);
  goal.seq = 3;
  goal.stamp_ns = 77;
  goal.goal = {4.0, -5.5, 0.3, true};
  ASSERT_TRUE(robot->outbox().publish(goal));
  ASSERT_TRUE(wait_until([&] { return robot->outbox().empty(); }, kDelivery));

  auto service = tr::make_transport(options_for(p.service_backend, Role::kService, p.domain));
  service->start();
  EXPECT_EQ(service->backend_name(), p.service_backend);
  ASSERT_TRUE(wait_until(
      [&] {
        return robot->matched(Topic::kSonar) > 0 && robot->matched(Topic::kPose) > 0 &&
               robot->matched(Topic::kCommand) > 0 && service->matched(Topic::kGoal) > 0 &&
               op->matched(Topic::kStatus) > 0;
      },
      kDiscovery))
      << "no discovery between " << p.robot_backend << " and " << p.service_backend
      << ": robot sonar/pose/cmd " << robot->matched(Topic::kSonar) << "/"
      << robot->matched(Topic::kPose) << "/" << robot->matched(Topic::kCommand) << ", service goal "
      << service->matched(Topic::kGoal) << ", operator status " << op->matched(Topic::kStatus);

  const tr::SonarSample scan = full_scan(id);
  tr::PoseSample pose;
  pose.robot_id.assign(id);
  pose.seq = 5;
  pose.stamp_ns = 99;
  pose.pose = {1.0, 2.0, 0.5};
  pose.linear_mps = 0.3;
  pose.angular_radps = -0.1;

  const tr::SonarSample* got_scan = nullptr;
  const tr::PoseSample* got_pose = nullptr;
  const tr::GoalSample* got_goal = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*robot, scan, pose);
        const auto slot = service->inbox().robots().find(id);
        if (!slot) {
          return false;
        }
        got_scan = service->inbox().latest_sonar(*slot);
        got_pose = service->inbox().latest_pose(*slot);
        got_goal = service->inbox().latest_goal(*slot);
        return got_scan != nullptr && got_pose != nullptr && got_goal != nullptr;
      },
      kDelivery))
      << "inputs did not arrive: sonar " << (got_scan != nullptr) << " pose "
      << (got_pose != nullptr) << " goal " << (got_goal != nullptr);
  EXPECT_EQ(got_scan->robot_id.view(), id);
  EXPECT_EQ(got_scan->seq, 42U);
  EXPECT_EQ(got_scan->stamp_ns, 1'234'567'890'123);
  ASSERT_EQ(got_scan->reading_count, core::kMaxReadings);
  EXPECT_EQ(got_scan->received_count, core::kMaxReadings);
  for (std::size_t i = 0; i < core::kMaxReadings; ++i) {
    const auto& a = got_scan->readings[i];
    const auto& b = scan.readings[i];
    ASSERT_EQ(a.bearing_rad, b.bearing_rad) << i;
    ASSERT_EQ(a.range_m, b.range_m) << i;
    ASSERT_EQ(a.mount_x_m, b.mount_x_m) << i;
    ASSERT_EQ(a.mount_y_m, b.mount_y_m) << i;
    ASSERT_EQ(a.min_range_m, b.min_range_m) << i;
    ASSERT_EQ(a.max_range_m, b.max_range_m) << i;
    ASSERT_EQ(a.cone_width_rad, b.cone_width_rad) << i;
    ASSERT_EQ(a.valid, b.valid) << i;
  }
  EXPECT_GT(got_scan->receive_ns, 0);
  EXPECT_EQ(got_pose->seq, 5U);
  EXPECT_EQ(got_pose->stamp_ns, 99);
  EXPECT_EQ(got_pose->pose.x_m, 1.0);
  EXPECT_EQ(got_pose->pose.y_m, 2.0);
  EXPECT_EQ(got_pose->pose.theta_rad, 0.5);
  EXPECT_EQ(got_pose->linear_mps, 0.3);
  EXPECT_EQ(got_pose->angular_radps, -0.1);
  EXPECT_EQ(got_goal->seq, 3U);
  EXPECT_EQ(got_goal->stamp_ns, 77);
  EXPECT_EQ(got_goal->goal.x_m, 4.0);
  EXPECT_EQ(got_goal->goal.y_m, -5.5);
  EXPECT_EQ(got_goal->goal.tolerance_m, 0.3);
  EXPECT_TRUE(got_goal->goal.active);

  tr::CommandSample cmd;
  cmd.robot_id.assign(id);
  cmd.seq = 9;
  cmd.stamp_ns = 555;
  cmd.command = {0.4, -0.2, -0.1};
  cmd.sonar_seq = 42;
  cmd.sonar_stamp_ns = scan.stamp_ns;
  cmd.pose_seq = 5;
  cmd.pose_stamp_ns = 99;
  cmd.planner_status = core::PlannerStatus::kOk;
  cmd.state = tr::RobotState::kActive;
  cmd.safe_stop = false;
  tr::StatusSample status;
  status.robot_id.assign(id);
  status.seq = 11;
  status.state = "active";
  status.planner_status = "ok";
  status.planner_mode = "fuzzy";
  status.goal_distance_m = 6.25;
  status.goal_active = true;
  status.pose_stale = true;
  status.cycles = 1000;
  status.overruns = 2;
  status.deadline_missed = 3;
  status.commands = 998;
  status.compute = {10.5, 20.25, 30.0};
  status.latency = {100.0, 200.0, 300.0};
  status.last_error = "sonar stale for 0.6 s";

  const tr::CommandSample* got_cmd = nullptr;
  const tr::StatusSample* got_status = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*service, cmd, status);
        const auto rs = robot->inbox().robots().find(id);
        const auto os = op->inbox().robots().find(id);
        got_cmd = rs ? robot->inbox().latest_command(*rs) : nullptr;
        got_status = os ? op->inbox().latest_status(*os) : nullptr;
        return got_cmd != nullptr && got_status != nullptr;
      },
      kDelivery))
      << "command or status did not arrive";
  EXPECT_EQ(got_cmd->seq, 9U);
  EXPECT_EQ(got_cmd->stamp_ns, 555);
  EXPECT_EQ(got_cmd->command.linear_mps, 0.4);
  EXPECT_EQ(got_cmd->command.angular_radps, -0.2);
  EXPECT_EQ(got_cmd->command.steering, -0.1);
  EXPECT_EQ(got_cmd->sonar_seq, 42U);
  EXPECT_EQ(got_cmd->sonar_stamp_ns, scan.stamp_ns);
  EXPECT_EQ(got_cmd->pose_seq, 5U);
  EXPECT_EQ(got_cmd->pose_stamp_ns, 99);
  EXPECT_EQ(got_cmd->planner_status, core::PlannerStatus::kOk);
  EXPECT_EQ(got_cmd->state, tr::RobotState::kActive);
  EXPECT_FALSE(got_cmd->safe_stop);
  EXPECT_EQ(got_status->seq, 11U);
  EXPECT_EQ(got_status->state.view(), "active");
  EXPECT_EQ(got_status->planner_status.view(), "ok");
  EXPECT_EQ(got_status->planner_mode.view(), "fuzzy");
  EXPECT_EQ(got_status->goal_distance_m, 6.25);
  EXPECT_TRUE(got_status->goal_active);
  EXPECT_FALSE(got_status->sonar_stale);
  EXPECT_TRUE(got_status->pose_stale);
  EXPECT_EQ(got_status->cycles, 1000U);
  EXPECT_EQ(got_status->overruns, 2U);
  EXPECT_EQ(got_status->deadline_missed, 3U);
  EXPECT_EQ(got_status->commands, 998U);
  EXPECT_EQ(got_status->compute.p99_us, 20.25);
  EXPECT_EQ(got_status->latency.max_us, 300.0);
  EXPECT_EQ(got_status->last_error.view(), "sonar stale for 0.6 s");

  // The publisher thread counts a write once it returned, maybe after the reader has the sample.
  ASSERT_TRUE(wait_until([&] { return service->outbox().empty(); }, kDelivery));
  const tr::EventCounters sc = service->counters();
  EXPECT_GE(sc.received[static_cast<std::size_t>(Topic::kSonar)], 1U);
  EXPECT_GE(sc.published[static_cast<std::size_t>(Topic::kCommand)], 1U);
  EXPECT_EQ(sc.invalid_wire, 0U);
  EXPECT_EQ(sc.write_failed[static_cast<std::size_t>(Topic::kCommand)], 0U);
  op->stop();
  robot->stop();
  service->stop();
}

// Sonar stops after one scan: the service's reader (requested 0.5 s) and the robot's writer
// (offered 0.25 s) both report the missed deadline, whichever vendor each side is.
TEST_P(TransportInterop, MissedSonarDeadlineIsCountedOnBothSides) {
  const Pairing& p = GetParam();
  const std::string id = unique_robot_id("deadline-" + p.robot_backend);
  auto service = tr::make_transport(options_for(p.service_backend, Role::kService, p.domain + 1));
  auto robot = tr::make_transport(options_for(p.robot_backend, Role::kRobot, p.domain + 1));
  service->start();
  robot->start();
  ASSERT_TRUE(wait_until([&] { return robot->matched(Topic::kSonar) > 0; }, kDiscovery));
  tr::SonarSample scan;
  scan.robot_id.assign(id);
  scan.reading_count = 1;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*robot, scan);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        return service->inbox().robots().find(id).has_value();
      },
      kDelivery));
  const auto sonar = static_cast<std::size_t>(Topic::kSonar);
  EXPECT_TRUE(wait_until(
      [&] {
        return service->counters().deadline_missed[sonar] > 0 &&
               robot->counters().deadline_missed[sonar] > 0;
      },
      std::chrono::seconds(5)))
      << "requested: " << service->counters().deadline_missed[sonar]
      << " offered: " << robot->counters().deadline_missed[sonar];
  robot->stop();
  service->stop();
}

// Domain ids: two per pairing (round trip, deadline), disjoint from tests/integration.
INSTANTIATE_TEST_SUITE_P(
    AllPairings, TransportInterop,
    ::testing::Values(
        Pairing{"cyclonedds", "cyclonedds", fuzzynav::testing::domains::kTransportInterop[0]},
        Pairing{"fastdds", "cyclonedds", fuzzynav::testing::domains::kTransportInterop[2]},
        Pairing{"cyclonedds", "fastdds", fuzzynav::testing::domains::kTransportInterop[4]},
        Pairing{"fastdds", "fastdds", fuzzynav::testing::domains::kTransportInterop[6]}),
    pairing_name<::testing::TestParamInfo<Pairing>>);

}  // namespace
}  // namespace fuzzynav::interop
