// Geometry (angles, frames) and the shared command mapping, as tables.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "core/geometry/frames.hpp"
#include "core/planner/command_mapping.hpp"
#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using geometry::kPi;

TEST(Geometry, NormalizeAngle) {
  const std::pair<double, double> rows[] = {
      {0.0, 0.0},
      {kPi, kPi},
      {-kPi, kPi},
      {3 * kPi, kPi},
      {-3 * kPi, kPi},
      {1.5 * kPi, -0.5 * kPi},
      {-1.5 * kPi, 0.5 * kPi},
      {2 * kPi, 0.0},
      {0.1, 0.1},
      {-0.1, -0.1},
      {100.0, 100.0 - 32 * kPi},
  };
  for (const auto& [in, expected] : rows) {
    const double out = geometry::normalize_angle(in);
    EXPECT_NEAR(out, expected, 1e-12) << in;
    EXPECT_GT(out, -kPi);
    EXPECT_LE(out, kPi);
  }
  EXPECT_TRUE(std::isnan(geometry::normalize_angle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_NEAR(geometry::angle_diff(-3.0, 3.0), 2 * kPi - 6.0, 1e-12);
}

TEST(Geometry, FramesRoundTripAndReadingPoint) {
  const geometry::Pose robot{{1.0, 2.0}, kPi / 2};
  const geometry::Vec2 ahead = geometry::robot_to_world(robot, {1.0, 0.0});
  EXPECT_NEAR(ahead.x(), 1.0, 1e-12);
  EXPECT_NEAR(ahead.y(), 3.0, 1e-12);
  const geometry::Vec2 back = geometry::world_to_robot(robot, ahead);
  EXPECT_NEAR(back.x(), 1.0, 1e-12);
  EXPECT_NEAR(back.y(), 0.0, 1e-12);
  // A sonar mounted 0.2 m left, looking left, sees a point at 0.5 m: (0, 0.7) in the robot.
  const geometry::Vec2 p = geometry::reading_point({0.0, 0.2}, kPi / 2, 0.5);
  EXPECT_NEAR(p.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.y(), 0.7, 1e-12);
  const auto s = geometry::segment_coordinates({0, 0}, {4, 0}, {1, -0.5});
  EXPECT_NEAR(s.along, 0.25, 1e-12);
  EXPECT_NEAR(s.lateral_m, -0.5, 1e-12);
}

class CommandMapping : public ::testing::Test {
 protected:
  PlannerConfig config_ = testing::shipped_config(PlannerKind::kApf);
  PlannerInput input_;
  LocalMemory state_;
  void SetUp() override { input_.limits = config_.limits; }
};

TEST_F(CommandMapping, AccelerationLimitsFromRest) {
  state_.last_step_ns = 0;
  const double dt = step_dt_s(state_, 100'000'000, config_.command);
  EXPECT_DOUBLE_EQ(dt, 0.1);
  const Command c = map_command({1.0, 1.0}, input_, state_, config_.command, 10.0, dt);
  EXPECT_NEAR(c.linear_mps, config_.limits.max_linear_accel_mps2 * dt, 1e-12);
  EXPECT_NEAR(c.angular_radps, config_.limits.max_angular_accel_radps2 * dt, 1e-12);
  EXPECT_DOUBLE_EQ(c.steering, 1.0);
}

TEST_F(CommandMapping, DtIsClamped) {
  state_.last_step_ns = 0;
  EXPECT_DOUBLE_EQ(step_dt_s(state_, 10'000'000'000, config_.command), kMaxStepDtS);
  EXPECT_DOUBLE_EQ(step_dt_s(state_, 0, config_.command), kMinStepDtS);
  EXPECT_DOUBLE_EQ(step_dt_s(state_, -5, config_.command), kMinStepDtS);
  state_.last_step_ns = -1;
  EXPECT_DOUBLE_EQ(step_dt_s(state_, 123, config_.command), config_.command.first_step_dt_s);
}

TEST_F(CommandMapping, SteadyStateAndSlowdowns) {
  struct Row {
    MotionRequest request;
    double goal_distance_m;
    double expected_v_fraction;
  };
  const CommandParams& p = config_.command;
  const Row rows[] = {
      {{0.0, 1.0}, 10.0, 1.0},
      {{0.5, 1.0}, 10.0, 1.0 - p.turn_slowdown * 0.5},
      {{-1.0, 0.5}, 10.0, 0.5 * (1.0 - p.turn_slowdown)},
      {{0.0, 1.0}, 0.5 * p.goal_slowdown_m, 0.5},
      {{0.0, 1.0}, 0.0, p.min_goal_speed_fraction},
      {{std::nan(""), std::nan("")}, 10.0, 0.0},
      {{3.0, 7.0}, 10.0, 1.0 - p.turn_slowdown},  // clamped to tau 1, fraction 1
  };
  for (const Row& row : rows) {
    // Previous command equal to the target: no acceleration limit in play.
    const double tau =
        std::isfinite(row.request.steering) ? std::clamp(row.request.steering, -1.0, 1.0) : 0.0;
    state_.last_step_ns = 0;
    state_.last_command.linear_mps = row.expected_v_fraction * config_.limits.max_linear_mps;
    state_.last_command.angular_radps = tau * config_.limits.max_angular_radps;
    const Command c = map_command(row.request, input_, state_, p, row.goal_distance_m, 0.1);
    EXPECT_NEAR(c.linear_mps, row.expected_v_fraction * config_.limits.max_linear_mps, 1e-12);
    EXPECT_NEAR(c.angular_radps, tau * config_.limits.max_angular_radps, 1e-12);
  }
}

TEST_F(CommandMapping, AckermannFollowsItsCurvature) {
  input_.limits.drive = DriveType::kAckermann;
  input_.limits.wheelbase_m = 0.5;
  input_.limits.max_steer_rad = 0.5;
  state_.last_step_ns = 0;
  state_.last_command.linear_mps = 0.4;
  const Command c = map_command({0.5, 0.5}, input_, state_, config_.command, 10.0, 0.1);
  const double curvature = std::tan(0.25) / 0.5;
  EXPECT_GT(c.linear_mps, 0.0);
  EXPECT_NEAR(c.angular_radps, curvature * c.linear_mps, 1e-12);
  // Full lock at full speed would exceed the turn-rate limit: speed drops instead.
  state_.last_command.linear_mps = config_.limits.max_linear_mps;
  input_.limits.max_angular_radps = 0.3;
  const Command sharp = map_command({1.0, 1.0}, input_, state_, config_.command, 10.0, 0.1);
  EXPECT_NEAR(std::abs(sharp.angular_radps), 0.3, 1e-12);
  EXPECT_NEAR(sharp.angular_radps / sharp.linear_mps, std::tan(0.5) / 0.5, 1e-12);
  // An Ackermann robot cannot turn in place.
  const Command stopped = map_command({1.0, 0.0}, input_, LocalMemory{}, config_.command, 10, 0.1);
  EXPECT_EQ(stopped.linear_mps, 0.0);
  EXPECT_EQ(stopped.angular_radps, 0.0);
}

TEST_F(CommandMapping, DifferentialTurnsInPlace) {
  state_.last_step_ns = 0;
  state_.last_command.angular_radps = config_.limits.max_angular_radps;
  const Command c = map_command({1.0, 0.0}, input_, state_, config_.command, 10.0, 0.1);
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(c.angular_radps, config_.limits.max_angular_radps);
}

}  // namespace
}  // namespace fuzzynav::core

namespace fuzzynav::core {
namespace {

// One obstacle point from a reading at the robot centre.
Perception one_point(double bearing_rad, double range_m, double cone_rad, double radius_m) {
  Perception p{};
  ObstaclePoint& o = p.points[0];
  o.mount_m = {0.0, 0.0};
  o.bearing_rad = bearing_rad;
  o.range_m = range_m;
  o.half_cone_rad = 0.5 * cone_rad;
  o.position_m = geometry::reading_point(o.mount_m, bearing_rad, range_m);
  o.distance_m = range_m;
  o.clearance_m = range_m - radius_m;
  o.angle_rad = bearing_rad;
  p.point_count = 1;
  return p;
}

TEST(BrakingGovernor, CapsSpeedToStoppingDistance) {
  const PlannerConfig config = testing::shipped_config(PlannerKind::kFuzzy);
  const RobotLimits& lim = config.limits;
  const CommandParams& cp = config.command;
  const double band = lim.radius_m + cp.side_margin_m;
  struct Row {
    double bearing_rad, range_m, cone_rad, expected_free_m;  // < 0: no cap expected
  };
  const Row rows[] = {
      {0.0, band + 0.10, 0.0, 0.10},  // dead ahead: free = range - band
      {0.0, band + 0.02, 0.0, 0.02},  // within the stop margin: stop
      {0.0, band + 5.0, 0.0, -1},     // far: no cap
      {1.2, 0.5, 0.0, -1},            // beside, outside the band
      {kPi, 0.4, 0.0, -1},            // behind
  };
  for (const Row& r : rows) {
    const double f = braking_speed_fraction(
        one_point(r.bearing_rad, r.range_m, r.cone_rad, lim.radius_m), lim, cp);
    if (r.expected_free_m < 0) {
      EXPECT_DOUBLE_EQ(f, 1.0) << r.bearing_rad << " " << r.range_m;
    } else {
      const double room = std::max(0.0, r.expected_free_m - cp.stop_margin_m);
      EXPECT_NEAR(
          f, std::min(1.0, std::sqrt(2 * lim.max_linear_accel_mps2 * room) / lim.max_linear_mps),
          1e-9)
          << r.range_m;
    }
  }
  // A sonar cone whose axis misses the band but whose edge reaches into it caps the speed.
  const double bearing = 1.0;
  EXPECT_DOUBLE_EQ(braking_speed_fraction(one_point(bearing, 0.45, 0.0, lim.radius_m), lim, cp),
                   1.0);
  EXPECT_LT(braking_speed_fraction(one_point(bearing, 0.45, 1.6, lim.radius_m), lim, cp), 1.0);
}

// The band's margin follows how well a point's place is known: a narrow beam's point gets
// beam_side_margin_m, a sonar cone's side_margin_m, and a memory point the margin of the
// scan's readings (cones if any reading has one). Straight ahead and on an arc alike.
TEST(BrakingGovernor, BeamsConesAndMemoryPointsHaveTheirOwnMargin) {
  const PlannerConfig config = testing::shipped_config(PlannerKind::kFuzzy);
  const RobotLimits& lim = config.limits;
  CommandParams cp = config.command;
  cp.side_margin_m = 0.06;
  cp.beam_side_margin_m = 0.01;
  // A point 0.2 m ahead (within the stopping distance), 0.03 m outside the beam band: inside
  // the cone band.
  const double lateral = lim.radius_m + 0.04;
  const double range = std::hypot(0.2, lateral);
  const double bearing = std::atan2(lateral, 0.2);
  const auto governor = [&](const Perception& p) {
    return std::make_pair(braking_speed_fraction(p, lim, cp),
                          arc_braking_speed_fraction(p, lim, cp, -0.01));
  };
  Perception beam = one_point(bearing, range, 0.0, lim.radius_m);
  EXPECT_EQ(governor(beam), std::make_pair(1.0, 1.0)) << "a beam outside its band";
  // The same place as a cone reading (a cone of almost zero width: the same three points).
  Perception cone = one_point(bearing, range, 1e-9, lim.radius_m);
  cone.cone_readings = true;
  EXPECT_LT(governor(cone).first, 1.0);
  EXPECT_LT(governor(cone).second, 1.0);
  // A memory point: a beam's margin when the scan has only beams, a cone's when it has cones.
  Perception memory = one_point(bearing, range, 0.0, lim.radius_m);
  memory.points[0].reading = kMemoryPoint;
  EXPECT_EQ(governor(memory), std::make_pair(1.0, 1.0));
  memory.cone_readings = true;
  EXPECT_LT(governor(memory).first, 1.0);
  EXPECT_LT(governor(memory).second, 1.0);
  // Equal margins: every kind of point is judged alike (the other modes' default).
  cp.beam_side_margin_m = cp.side_margin_m;
  EXPECT_LT(governor(beam).first, 1.0);
}

// perceive() says whether the scan has cones.
TEST(Perceive, SaysWhetherTheScanHasCones) {
  const PlannerConfig config = testing::shipped_config(PlannerKind::kFuzzy);
  std::array<RangeReading, 2> readings{};
  for (RangeReading& r : readings) {
    r.valid = true;
    r.range_m = 2.0;
    r.min_range_m = 0.1;
    r.max_range_m = 5.0;
  }
  PlannerInput input;
  input.limits = config.limits;
  input.goal = Goal{5.0, 0.0, 0.3, true};
  input.readings = readings;
  Perception p{};
  perceive(input, {}, p);
  EXPECT_FALSE(p.cone_readings);
  readings[1].cone_width_rad = 0.4;
  perceive(input, {}, p);
  EXPECT_TRUE(p.cone_readings);
  readings[1].valid = false;  // an invalid reading's cone does not count
  perceive(input, {}, p);
  EXPECT_FALSE(p.cone_readings);
}

}  // namespace
}  // namespace fuzzynav::core
