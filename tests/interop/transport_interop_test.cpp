// Every pairing of the two transport backends over loopback DDS, in one process: a robot and
// an operator of one vendor against a service of the other (or the same). Inputs flow robot ->
// service, commands service -> robot, statuses service -> operator; keys are robot ids; the
// goal is transient local across vendors; deadline events fire on both sides; a viewer of the
// robot's vendor reads all of it and the service's planner_debug.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <ostream>
#include <string>

#include "server/transport/transport.hpp"
#include "tests/interop/interop_support.hpp"
#include "tests/interop/publish_when_drained.hpp"
#include "tests/support/domain_ids.hpp"
#include "tests/transport/wire_samples.hpp"

namespace fuzzynav::interop {
namespace {

namespace tr = server::transport;
using tr::Topic;

constexpr auto kDiscovery = std::chrono::seconds(15);
constexpr auto kDelivery = std::chrono::seconds(10);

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

// A viewer (fuzzynav-viz) of the robot's vendor reads every topic: the robot's inputs, the
// service's commands and statuses, and the service's debug samples, full-size (256 points,
// 1024 memory cells: 17 kB, fragmented by both vendors) and small, each field as sent.
TEST_P(TransportInterop, AViewerReadsEveryTopicIncludingPlannerDebug) {
  const Pairing& p = GetParam();
  namespace domains = fuzzynav::testing::domains;
  const int domain = domains::kInteropViewer[(p.domain - domains::kTransportInterop.first) / 2];
  const std::string id = unique_robot_id("viewed-" + p.robot_backend);
  const std::string small_id = id + "-small";
  auto service = tr::make_transport(options_for(p.service_backend, Role::kService, domain));
  auto robot = tr::make_transport(options_for(p.robot_backend, Role::kRobot, domain));
  auto viewer = tr::make_transport(options_for(p.robot_backend, Role::kViewer, domain));
  service->start();
  robot->start();
  viewer->start();
  ASSERT_TRUE(wait_until(
      [&] {
        for (const Topic t : tr::kTopics) {
          if (viewer->matched(t) == 0) {
            return false;
          }
        }
        return true;
      },
      kDiscovery))
      << "viewer sonar/pose/goal/cmd/status/planner_debug " << viewer->matched(Topic::kSonar) << "/"
      << viewer->matched(Topic::kPose) << "/" << viewer->matched(Topic::kGoal) << "/"
      << viewer->matched(Topic::kCommand) << "/" << viewer->matched(Topic::kStatus) << "/"
      << viewer->matched(Topic::kDebug);

  tr::SonarSample scan = full_scan(id);
  scan.received_count = scan.reading_count;  // what the receiver counts
  tr::PoseSample pose;
  pose.robot_id.assign(id);
  pose.seq = 6;
  pose.pose = {-1.0, 3.0, 0.25};
  tr::GoalSample goal;
  goal.robot_id.assign(id);
  goal.seq = 7;
  goal.goal = {2.0, 2.5, 0.4, true};
  tr::CommandSample cmd;
  cmd.robot_id.assign(id);
  cmd.seq = 12;
  cmd.command = {0.25, 0.5, 0.125};
  cmd.planner_status = core::PlannerStatus::kTrapped;
  cmd.state = tr::RobotState::kActive;
  cmd.safe_stop = false;
  tr::StatusSample status;
  status.robot_id.assign(id);
  status.seq = 13;
  status.state = "active";
  status.last_error = "none";
  // 17 kB each: on the heap, not this thread's stack.
  const auto debug = std::make_unique<tr::DebugSample>();
  server::testing::fill_debug(*debug, static_cast<std::uint32_t>(core::kMaxReadings),
                              static_cast<std::uint32_t>(tr::kMaxDebugMemoryCells));
  debug->robot_id.assign(id);
  const auto small_debug = std::make_unique<tr::DebugSample>();
  server::testing::fill_debug(*small_debug, 3, 2);
  small_debug->robot_id.assign(small_id);
  small_debug->seq = 99;
  small_debug->has_subgoal = false;
  small_debug->planner_status = core::PlannerStatus::kOk;

  tr::Inbox& in = viewer->inbox();
  const tr::SonarSample* got_scan = nullptr;
  const tr::PoseSample* got_pose = nullptr;
  const tr::GoalSample* got_goal = nullptr;
  const tr::CommandSample* got_cmd = nullptr;
  const tr::StatusSample* got_status = nullptr;
  const tr::DebugSample* got_debug = nullptr;
  const tr::DebugSample* got_small = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*robot, scan, pose, goal);
        publish_when_drained(*service, cmd, status, *debug, *small_debug);
        const auto slot = in.robots().find(id);
        const auto small_slot = in.robots().find(small_id);
        if (slot) {
          got_scan = in.latest_sonar(*slot);
          got_pose = in.latest_pose(*slot);
          got_goal = in.latest_goal(*slot);
          got_cmd = in.latest_command(*slot);
          got_status = in.latest_status(*slot);
          got_debug = in.latest_debug(*slot);
        }
        if (small_slot) {
          got_small = in.latest_debug(*small_slot);
        }
        return got_scan != nullptr && got_pose != nullptr && got_goal != nullptr &&
               got_cmd != nullptr && got_status != nullptr && got_debug != nullptr &&
               got_small != nullptr;
      },
      kDelivery))
      << "the viewer lacks sonar " << (got_scan != nullptr) << " pose " << (got_pose != nullptr)
      << " goal " << (got_goal != nullptr) << " cmd " << (got_cmd != nullptr) << " status "
      << (got_status != nullptr) << " debug " << (got_debug != nullptr) << " small debug "
      << (got_small != nullptr);
  EXPECT_TRUE(server::testing::same_wire(*got_scan, scan));
  EXPECT_TRUE(server::testing::same_wire(*got_pose, pose));
  EXPECT_TRUE(server::testing::same_wire(*got_goal, goal));
  EXPECT_TRUE(server::testing::same_wire(*got_cmd, cmd));
  EXPECT_TRUE(server::testing::same_wire(*got_status, status));
  EXPECT_EQ(got_debug->point_count, core::kMaxReadings);
  EXPECT_EQ(got_debug->memory_count, tr::kMaxDebugMemoryCells);
  EXPECT_TRUE(server::testing::same_wire(*got_debug, *debug));
  EXPECT_GT(got_debug->receive_ns, 0);
  EXPECT_EQ(got_small->point_count, 3U);
  EXPECT_EQ(got_small->memory_count, 2U);
  EXPECT_TRUE(server::testing::same_wire(*got_small, *small_debug));

  const tr::EventCounters vc = viewer->counters();
  EXPECT_EQ(vc.invalid_wire, 0U);
  EXPECT_GE(vc.received[tr::index(Topic::kDebug)], 2U);
  for (const Topic t : tr::kTopics) {
    EXPECT_EQ(vc.published[tr::index(t)], 0U) << to_string(t);
  }
  ASSERT_TRUE(wait_until([&] { return service->outbox().empty(); }, kDelivery));
  EXPECT_EQ(service->counters().write_failed[tr::index(Topic::kDebug)], 0U);
  viewer->stop();
  robot->stop();
  service->stop();
}

// Domain ids: two per pairing (round trip, deadline), disjoint from tests/integration; the
// viewer test has a block of its own (kInteropViewer, one per pairing).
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
