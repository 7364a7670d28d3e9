// The ROS 2 profile in every pairing of the two backends, in one process over loopback: a
// sonar robot (Range per sonar, Odometry, PoseStamped goal) and a lidar robot (LaserScan)
// against a service, Twist commands back, DiagnosticArray statuses to an operator. The samples
// cross vendors under ROS 2's topic and type names with no key; every wait is bounded.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <thread>

#include "server/transport/ros2/ros2_profile.hpp"
#include "server/transport/transport.hpp"
#include "tests/interop/interop_support.hpp"
#include "tests/interop/publish_when_drained.hpp"
#include "tests/support/domain_ids.hpp"

namespace fuzzynav::interop {
namespace {

namespace tr = server::transport;
using tr::Topic;

constexpr auto kDiscovery = std::chrono::seconds(15);
constexpr auto kDelivery = std::chrono::seconds(10);
constexpr std::size_t kSonars = 8;

// The ring's mounts: sonar i at radius 0.2 m, facing outwards.
tr::Ros2Frame ring_frame(std::size_t i) {
  const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / kSonars;
  return {tr::ros2::sonar_frame(i), 0.2 * std::cos(a), 0.2 * std::sin(a), a};
}

tr::TransportOptions ros2_options(const std::string& backend, Role role, int domain) {
  tr::TransportOptions o = options_for(backend, role, domain);
  o.profile = tr::Profile::kRos2;
  o.ros2.namespaces = {"sonar_bot", "lidar_bot"};
  for (std::size_t i = 0; i < kSonars; ++i) {
    o.ros2.frames.push_back(ring_frame(i));
  }
  o.ros2.frames.push_back({"base_scan", 0.05, 0.0, 0.0});
  o.ros2.goal_tolerance_m = 0.4;
  return o;
}

tr::TransportOptions robot_options(const std::string& backend, int domain, const std::string& ns,
                                   bool range) {
  tr::TransportOptions o = ros2_options(backend, Role::kRobot, domain);
  o.ros2.namespaces = {ns};
  o.ros2.robot_sends_range = range;
  o.participant_name = "interop_ros2_" + ns;
  return o;
}

tr::SonarSample ring_scan(const std::string& id) {
  tr::SonarSample s;
  s.robot_id.assign(id);
  s.stamp_ns = 1'700'000'000'123'456'789;
  s.reading_count = kSonars;
  for (std::size_t i = 0; i < kSonars; ++i) {
    auto& r = s.readings[i];
    const tr::Ros2Frame f = ring_frame(i);
    r.bearing_rad = f.yaw_rad;
    r.mount_x_m = f.x_m;
    r.mount_y_m = f.y_m;
    r.range_m = 0.5 + 0.25 * static_cast<double>(i);
    r.min_range_m = 0.05;
    r.max_range_m = 2.0;  // readings 6 and 7 are beyond: sent as +Inf
    r.cone_width_rad = 0.3;
    r.valid = i != 3;  // sent as NaN
  }
  return s;
}

tr::SonarSample lidar_scan(const std::string& id) {
  tr::SonarSample s;
  s.robot_id.assign(id);
  s.stamp_ns = 42;
  s.reading_count = 72;
  for (std::size_t i = 0; i < 72; ++i) {
    auto& r = s.readings[i];
    r.bearing_rad = -std::numbers::pi + 2.0 * std::numbers::pi * static_cast<double>(i) / 72.0;
    r.range_m = 1.0 + 0.01 * static_cast<double>(i);
    r.min_range_m = 0.1;
    r.max_range_m = 8.0;
    r.valid = true;
  }
  return s;
}

class Ros2ProfileInterop : public ::testing::TestWithParam<Pairing> {};

TEST_P(Ros2ProfileInterop, RosTypedInputsCommandsAndDiagnosticsCrossVendors) {
  const Pairing& p = GetParam();
  auto service = tr::make_transport(ros2_options(p.service_backend, Role::kService, p.domain));
  auto sonar_bot = tr::make_transport(robot_options(p.robot_backend, p.domain, "sonar_bot", true));
  auto lidar_bot = tr::make_transport(robot_options(p.robot_backend, p.domain, "lidar_bot", false));
  auto op = tr::make_transport(ros2_options(p.robot_backend, Role::kOperator, p.domain));
  service->start();
  sonar_bot->start();
  lidar_bot->start();
  op->start();
  // The plan names ROS 2's topics.
  bool has_range = false;
  for (const tr::Endpoint& e : service->plan().endpoints) {
    has_range = has_range || e.name == "rt/sonar_bot/range";
  }
  EXPECT_TRUE(has_range);
  ASSERT_TRUE(wait_until(
      [&] {
        return sonar_bot->matched(Topic::kSonar) > 0 && sonar_bot->matched(Topic::kPose) > 0 &&
               sonar_bot->matched(Topic::kGoal) > 0 && sonar_bot->matched(Topic::kCommand) > 0 &&
               lidar_bot->matched(Topic::kSonar) > 0 && op->matched(Topic::kStatus) > 0 &&
               op->matched(Topic::kGoal) > 0;
      },
      kDiscovery))
      << "no discovery over loopback";

  // Range per sonar, assembled into one scan with the configured mounts.
  const tr::SonarSample ring = ring_scan("sonar_bot");
  tr::PoseSample pose;
  pose.robot_id.assign("sonar_bot");
  pose.stamp_ns = 5;
  pose.pose = {1.5, -2.0, 2.5};
  pose.linear_mps = 0.3;
  pose.angular_radps = -0.1;
  const tr::SonarSample* got = nullptr;
  const tr::PoseSample* got_pose = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*sonar_bot, ring, pose);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto slot = service->inbox().robots().find("sonar_bot");
        got = slot ? service->inbox().latest_sonar(*slot) : nullptr;
        got_pose = slot ? service->inbox().latest_pose(*slot) : nullptr;
        return got != nullptr && got->reading_count == kSonars && got_pose != nullptr;
      },
      kDelivery))
      << "scan " << (got != nullptr ? got->reading_count : 0U) << " readings, pose "
      << (got_pose != nullptr) << ", robot write failures "
      << sonar_bot->counters().write_failed[tr::index(Topic::kSonar)] << "/"
      << sonar_bot->counters().write_failed[tr::index(Topic::kPose)] << ", invalid wire "
      << service->counters().invalid_wire << ", received "
      << service->counters().received[tr::index(Topic::kSonar)] << "/"
      << service->counters().received[tr::index(Topic::kPose)];
  EXPECT_EQ(got->stamp_ns, ring.stamp_ns);
  for (std::size_t i = 0; i < kSonars; ++i) {
    SCOPED_TRACE(i);
    const auto& r = got->readings[i];
    const tr::Ros2Frame f = ring_frame(i);
    EXPECT_NEAR(r.bearing_rad, std::remainder(f.yaw_rad, 2.0 * std::numbers::pi), 1e-9);
    EXPECT_DOUBLE_EQ(r.mount_x_m, f.x_m);
    EXPECT_DOUBLE_EQ(r.mount_y_m, f.y_m);
    EXPECT_NEAR(r.cone_width_rad, 0.3, 1e-6);
    EXPECT_NEAR(r.max_range_m, 2.0, 1e-6);
    EXPECT_EQ(r.valid, i != 3);
    if (i == 3) {
      continue;
    }
    // Beyond reach travels as +Inf and comes back as "nothing within max range".
    EXPECT_NEAR(r.range_m, std::min(ring.readings[i].range_m, 2.0), 1e-6);
  }
  EXPECT_NEAR(got_pose->pose.x_m, 1.5, 1e-12);
  EXPECT_NEAR(got_pose->pose.y_m, -2.0, 1e-12);
  EXPECT_NEAR(got_pose->pose.theta_rad, 2.5, 1e-12);
  EXPECT_NEAR(got_pose->linear_mps, 0.3, 1e-12);
  EXPECT_NEAR(got_pose->angular_radps, -0.1, 1e-12);

  // A LaserScan from a frame ahead of base_link.
  const tr::SonarSample lidar = lidar_scan("lidar_bot");
  const tr::SonarSample* got_lidar = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*lidar_bot, lidar);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto slot = service->inbox().robots().find("lidar_bot");
        got_lidar = slot ? service->inbox().latest_sonar(*slot) : nullptr;
        return got_lidar != nullptr;
      },
      kDelivery));
  ASSERT_EQ(got_lidar->reading_count, 72U);
  for (std::size_t i = 0; i < 72; i += 7) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(std::remainder(got_lidar->readings[i].bearing_rad - lidar.readings[i].bearing_rad,
                               2.0 * std::numbers::pi),
                0.0, 1e-5);
    EXPECT_NEAR(got_lidar->readings[i].range_m, lidar.readings[i].range_m, 1e-5);
    EXPECT_DOUBLE_EQ(got_lidar->readings[i].mount_x_m, 0.05);  // base_scan's mount
  }

  // goal_pose from an operator, with the configured tolerance.
  tr::GoalSample goal;
  goal.robot_id.assign("sonar_bot");
  goal.goal = {4.0, -5.5, 0.0, true};
  const tr::GoalSample* got_goal = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*op, goal);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto slot = service->inbox().robots().find("sonar_bot");
        got_goal = slot ? service->inbox().latest_goal(*slot) : nullptr;
        return got_goal != nullptr;
      },
      kDelivery));
  EXPECT_DOUBLE_EQ(got_goal->goal.x_m, 4.0);
  EXPECT_DOUBLE_EQ(got_goal->goal.y_m, -5.5);
  EXPECT_DOUBLE_EQ(got_goal->goal.tolerance_m, 0.4);
  EXPECT_TRUE(got_goal->goal.active);

  // cmd_vel to the robot of its namespace only.
  tr::CommandSample cmd;
  cmd.robot_id.assign("lidar_bot");
  cmd.command = {0.45, -0.3, -0.2};
  const tr::CommandSample* got_cmd = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*service, cmd);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto slot = lidar_bot->inbox().robots().find("lidar_bot");
        got_cmd = slot ? lidar_bot->inbox().latest_command(*slot) : nullptr;
        return got_cmd != nullptr;
      },
      kDelivery));
  EXPECT_DOUBLE_EQ(got_cmd->command.linear_mps, 0.45);
  EXPECT_DOUBLE_EQ(got_cmd->command.angular_radps, -0.3);
  EXPECT_FALSE(sonar_bot->inbox().robots().find("lidar_bot").has_value());

  // Health on /diagnostics, every field back.
  tr::StatusSample st;
  st.robot_id.assign("sonar_bot");
  st.seq = 17;
  st.stamp_ns = -3;
  st.state.assign("stale");
  st.planner_status.assign("ok");
  st.planner_mode.assign("navigator");
  st.goal_distance_m = 3.25;
  st.goal_active = true;
  st.sonar_stale = true;
  st.cycles = 123456789012ULL;
  st.overruns = 4;
  st.records_dropped = 9;
  st.compute = {12.5, 40.25, 99.0};
  st.latency = {0.1, 0.2, 1e-7};
  st.last_error.assign("sonar older than 0.5 s");
  const tr::StatusSample* got_st = nullptr;
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*service, st);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto slot = op->inbox().robots().find("sonar_bot");
        got_st = slot ? op->inbox().latest_status(*slot) : nullptr;
        return got_st != nullptr;
      },
      kDelivery));
  EXPECT_EQ(got_st->seq, 17U);
  EXPECT_EQ(got_st->stamp_ns, -3);
  EXPECT_EQ(got_st->state.view(), "stale");
  EXPECT_EQ(got_st->planner_mode.view(), "navigator");
  EXPECT_DOUBLE_EQ(got_st->goal_distance_m, 3.25);
  EXPECT_TRUE(got_st->goal_active);
  EXPECT_TRUE(got_st->sonar_stale);
  EXPECT_FALSE(got_st->pose_stale);
  EXPECT_EQ(got_st->cycles, 123456789012ULL);
  EXPECT_EQ(got_st->overruns, 4U);
  EXPECT_EQ(got_st->records_dropped, 9U);
  EXPECT_DOUBLE_EQ(got_st->compute.p99_us, 40.25);
  EXPECT_DOUBLE_EQ(got_st->latency.max_us, 1e-7);
  EXPECT_EQ(got_st->last_error.view(), "sonar older than 0.5 s");
  EXPECT_EQ(tr::ros2::diagnostic_level(*got_st), 2);  // ERROR: a stale stop
  EXPECT_EQ(service->counters().invalid_wire, 0U);
  EXPECT_EQ(op->counters().invalid_wire, 0U);
  op->stop();
  lidar_bot->stop();
  sonar_bot->stop();
  service->stop();
}

TEST_P(Ros2ProfileInterop, TwistStampedCommandsWhenConfigured) {
  const Pairing& p = GetParam();
  tr::TransportOptions so = ros2_options(p.service_backend, Role::kService, p.domain);
  so.ros2.twist_stamped = true;
  tr::TransportOptions ro = robot_options(p.robot_backend, p.domain, "lidar_bot", false);
  ro.ros2.twist_stamped = true;
  auto service = tr::make_transport(so);
  auto robot = tr::make_transport(ro);
  service->start();
  robot->start();
  ASSERT_TRUE(wait_until([&] { return robot->matched(Topic::kCommand) > 0; }, kDiscovery));
  tr::CommandSample cmd;
  cmd.robot_id.assign("lidar_bot");
  cmd.command = {0.2, 0.7, 0.5};
  const tr::CommandSample* got = nullptr;
  const std::int64_t before = tr::ros2::wall_clock_ns();
  ASSERT_TRUE(wait_until(
      [&] {
        publish_when_drained(*service, cmd);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto slot = robot->inbox().robots().find("lidar_bot");
        got = slot ? robot->inbox().latest_command(*slot) : nullptr;
        return got != nullptr;
      },
      kDelivery));
  EXPECT_DOUBLE_EQ(got->command.linear_mps, 0.2);
  EXPECT_DOUBLE_EQ(got->command.angular_radps, 0.7);
  EXPECT_GE(got->stamp_ns, before);  // the header stamp: the service's wall clock
  robot->stop();
  service->stop();
}

INSTANTIATE_TEST_SUITE_P(
    AllPairings, Ros2ProfileInterop,
    ::testing::Values(Pairing{"cyclonedds", "cyclonedds",
                              fuzzynav::testing::domains::kRos2Profile[0]},
                      Pairing{"fastdds", "cyclonedds", fuzzynav::testing::domains::kRos2Profile[1]},
                      Pairing{"cyclonedds", "fastdds", fuzzynav::testing::domains::kRos2Profile[2]},
                      Pairing{"fastdds", "fastdds", fuzzynav::testing::domains::kRos2Profile[3]}),
    pairing_name<::testing::TestParamInfo<Pairing>>);

}  // namespace
}  // namespace fuzzynav::interop
