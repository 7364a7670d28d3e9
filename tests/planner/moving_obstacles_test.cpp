// Moving obstacles in mode navigator (moving_obstacles.hpp) on hand-made scans: a disc that
// moves through space seen free is followed with its velocity and flagged, a still or
// jittering one is not, the memory leaves a moving return unmarked, an approaching object
// adds predicted points nearer than it is while a receding one does not, and avoid() yields
// to a crossing object while it leaves the command alone when nothing moves, and backs away
// from one coming head-on where nothing else keeps clear.
#include "core/planner/moving_obstacles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/planner/navigator.hpp"
#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::kStepNs;
using testing::shipped_config;

NavigatorParams navigator_params() {
  return shipped_config(PlannerKind::kFuzzy, TrapMode::kNavigator).navigator;
}

// A robot at the origin facing +x; the memory knows the square [-1, 6] x [-4, 4] free.
class Movers : public ::testing::Test {
 protected:
  void SetUp() override {
    memory.reset(navigator_params());
    memory.update(std::span<const RangeReading>{}, Pose2D{}, 0.0);  // places the window
    for (double x = -1.0; x <= 6.0; x += 0.05) {
      for (double y = -4.0; y <= 4.0; y += 0.05) memory.set_log_odds(memory.cell_of(x, y), -2.0);
    }
    params = moving_params(navigator_params());
  }

  // The front arc (facing the robot) of a disc of radius 0.5 at `centre`, as beam returns
  // from the robot's centre, one per reading index from `first`.
  void add_disc(const geometry::Vec2& centre, std::uint16_t first = 0) {
    const double d = centre.norm();
    const double bearing = std::atan2(centre.y(), centre.x());
    for (int k = -3; k <= 3; ++k) {
      const double a = bearing + k * 0.03;
      // Nearest intersection of the ray at angle a with the disc.
      const geometry::Vec2 u{std::cos(a), std::sin(a)};
      const double b = u.dot(centre);
      const double disc = b * b - (d * d - 0.25);
      if (disc < 0.0) continue;
      const double r = b - std::sqrt(disc);
      ObstaclePoint& o = perception.points[perception.point_count++];
      o.position_m = u * r;
      o.distance_m = r;
      o.clearance_m = r - 0.3;
      o.angle_rad = a;
      o.reading = static_cast<std::uint16_t>(first + static_cast<std::uint16_t>(k + 3));
      o.mount_m = {0.0, 0.0};
      o.bearing_rad = a;
      o.range_m = r;
      o.half_cone_rad = 0.0;
    }
  }

  // Steps the tracker `steps` times with the disc at centre(i).
  template <typename Centre>
  void follow(int steps, Centre centre) {
    for (int i = 0; i < steps; ++i) {
      perception = Perception{};
      add_disc(centre(i));
      tracker.update(perception, pose, memory, i * kStepNs, params, moving);
    }
  }

  const MovingObstacles::Track* moving_track() const {
    for (const MovingObstacles::Track& t : tracker.tracks()) {
      if (tracker.moves(t, params)) return &t;
    }
    return nullptr;
  }

  ObstacleMemory memory;
  MovingParams params;
  MovingObstacles tracker;
  Perception perception{};
  geometry::Pose pose{};
  std::vector<std::uint8_t> moving = std::vector<std::uint8_t>(16, 0);
};

TEST_F(Movers, ADiscCrossingFreeSpaceIsFollowedWithItsVelocity) {
  // 0.6 m/s towards -y, 3 m ahead.
  follow(12, [](int i) { return geometry::Vec2{3.0, 1.5 - 0.06 * i}; });
  const MovingObstacles::Track* t = moving_track();
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->velocity_mps.x(), 0.0, 0.1);
  EXPECT_NEAR(t->velocity_mps.y(), -0.6, 0.1);
  EXPECT_EQ(tracker.moving_count(params), 1U);
  EXPECT_EQ(moving[3], 1) << "its returns are flagged: the memory does not mark them";
}

TEST_F(Movers, ItTakesSixStepsToBelieveAThingMoves) {
  follow(5, [](int i) { return geometry::Vec2{3.0, 1.5 - 0.06 * i}; });
  EXPECT_EQ(moving_track(), nullptr);
  EXPECT_EQ(moving[3], 0);
}

TEST_F(Movers, AStillDiscAndAJitteringOneDoNotMove) {
  follow(12, [](int) { return geometry::Vec2{3.0, 0.5}; });
  EXPECT_EQ(moving_track(), nullptr) << "still";
  // To and fro by 8 cm every step (what a still surface's returns do): fast but going nowhere.
  follow(12, [](int i) { return geometry::Vec2{3.0, 0.5 + (i % 2 == 0 ? 0.04 : -0.04)}; });
  EXPECT_EQ(moving_track(), nullptr) << "jittering";
}

TEST_F(Movers, WhereTheMemoryRemembersAnObstacleNothingIsNew) {
  // The same crossing disc, but its way is a remembered wall (or unknown): a still surface
  // seen from a moving robot looks the same, so it is not followed.
  for (double y = -2.0; y <= 2.0; y += 0.05) {
    for (double x = 2.3; x <= 2.8; x += 0.05) memory.set_log_odds(memory.cell_of(x, y), 2.0);
  }
  follow(12, [](int i) { return geometry::Vec2{3.0, 1.5 - 0.06 * i}; });
  EXPECT_EQ(moving_track(), nullptr);
}

TEST_F(Movers, ASonarReturnCountsOnlyWhenItsArcIsFree) {
  // One cone whose axis point lies in free space but whose arc lies along a remembered
  // obstacle on its left third: the return may come from there, so it is no candidate.
  for (double x = 1.3; x <= 2.4; x += 0.05) {
    for (double y = 0.2; y <= 0.6; y += 0.05) memory.set_log_odds(memory.cell_of(x, y), 2.0);
  }
  for (int i = 0; i < 12; ++i) {
    perception = Perception{};
    ObstaclePoint& o = perception.points[perception.point_count++];
    const double r = 2.2 - 0.06 * i;
    o.position_m = {r, 0.0};
    o.distance_m = r;
    o.clearance_m = r - 0.3;
    o.angle_rad = 0.0;
    o.reading = 0;
    o.mount_m = {0.0, 0.0};
    o.bearing_rad = 0.0;
    o.range_m = r;
    o.half_cone_rad = 0.22;
    tracker.update(perception, pose, memory, i * kStepNs, params, moving);
  }
  EXPECT_EQ(moving_track(), nullptr);
  // The same cone with its arc in free space: followed.
  memory.reset(navigator_params());
  SetUp();
  tracker.reset();
  for (int i = 0; i < 12; ++i) {
    perception.points[0].range_m = perception.points[0].distance_m = 2.2 - 0.06 * i;
    perception.points[0].position_m = {2.2 - 0.06 * i, 0.0};
    perception.point_count = 1;
    tracker.update(perception, pose, memory, i * kStepNs, params, moving);
  }
  EXPECT_NE(moving_track(), nullptr);
}

TEST_F(Movers, AnApproachingObjectGetsPredictedPointsNearerAndARecedingOneFarther) {
  follow(12, [](int i) { return geometry::Vec2{3.5 - 0.08 * i, 0.0}; });  // coming at 0.8 m/s
  ASSERT_NE(moving_track(), nullptr);
  double nearest_now = 1e9;
  for (std::size_t i = 0; i < perception.point_count; ++i) {
    nearest_now = std::min(nearest_now, perception.points[i].clearance_m);
  }
  const std::size_t before = perception.point_count;
  const std::size_t added = tracker.append_predicted(perception, pose, 0.3, params);
  ASSERT_GT(added, 0U);
  double nearest_predicted = 1e9;
  for (std::size_t i = before; i < perception.point_count; ++i) {
    EXPECT_EQ(perception.points[i].reading, kPredictedPoint);
    nearest_predicted = std::min(nearest_predicted, perception.points[i].clearance_m);
  }
  EXPECT_LT(nearest_predicted, nearest_now - 1.0) << "0.8 m/s over the 2 s horizon: 1.6 m nearer";

  MovingObstacles leaving;
  tracker = leaving;
  follow(12, [](int i) { return geometry::Vec2{1.5 + 0.08 * i, 0.0}; });  // leaving at 0.8 m/s
  ASSERT_NE(moving_track(), nullptr);
  nearest_now = 1e9;
  for (std::size_t i = 0; i < perception.point_count; ++i) {
    nearest_now = std::min(nearest_now, perception.points[i].clearance_m);
  }
  const std::size_t start = perception.point_count;
  tracker.append_predicted(perception, pose, 0.3, params);
  for (std::size_t i = start; i < perception.point_count; ++i) {
    EXPECT_GT(perception.points[i].clearance_m, nearest_now) << "predicted farther off";
  }
}

TEST_F(Movers, AvoidYieldsToACrossingObjectAndLeavesTheCommandAloneOtherwise) {
  RobotLimits limits = jackal_limits();
  const Command full{0.8, 0.0, 0.0};
  // Nothing moves: the planned command as it is.
  follow(12, [](int) { return geometry::Vec2{3.0, 0.5}; });
  const Command same = tracker.avoid(pose, full, full, 0.1, limits, perception, moving, params);
  EXPECT_EQ(same.linear_mps, full.linear_mps);
  EXPECT_EQ(same.angular_radps, full.angular_radps);
  // A disc crossing 2 m ahead at 0.6 m/s, about to cut the robot's line: full speed straight
  // on meets it, so the command changes (slower or turning) to one that keeps clear.
  MovingObstacles fresh;
  tracker = fresh;
  follow(12, [](int i) { return geometry::Vec2{2.2, 1.6 - 0.06 * i}; });
  ASSERT_NE(moving_track(), nullptr);
  const Command avoiding = tracker.avoid(pose, full, full, 0.1, limits, perception, moving, params);
  EXPECT_TRUE(avoiding.linear_mps < full.linear_mps || avoiding.angular_radps != 0.0)
      << avoiding.linear_mps << " " << avoiding.angular_radps;
  // Within the acceleration limits of one step.
  EXPECT_GE(avoiding.linear_mps, 0.8 - limits.max_linear_accel_mps2 * 0.1 - 1e-12);
  EXPECT_LE(std::abs(avoiding.angular_radps), limits.max_angular_accel_radps2 * 0.1 + 1e-12);
}

TEST_F(Movers, BetweenWallsItBacksAwayFromAFastObjectComingHeadOnUnlessTurnedOffOrBlocked) {
  const RobotLimits limits = jackal_limits();
  const Command planned{0.8, 0.0, 0.0};
  const Command standing{0.0, 0.0, 0.0};
  // Coming head-on at 1.2 m/s, 2.2 m off after the last step: a standing robot is met in about
  // 1.1 s, and walls 0.7 m to either side leave no room to turn out of its way.
  follow(12, [](int i) { return geometry::Vec2{3.5 - 0.12 * i, 0.0}; });
  ASSERT_NE(moving_track(), nullptr);
  const auto add_still = [&](double x, double y) {
    ObstaclePoint& o = perception.points[perception.point_count++];
    o.position_m = {x, y};
    o.distance_m = std::hypot(x, y);
    o.clearance_m = o.distance_m - limits.radius_m;
    o.angle_rad = std::atan2(y, x);
    o.reading = 12;  // a reading not flagged as moving
    o.range_m = o.distance_m;
  };
  for (double x = -3.0; x <= 3.0; x += 0.1) {
    add_still(x, 0.7);
    add_still(x, -0.7);
  }
  const Perception walls = perception;
  const Command backing =
      tracker.avoid(pose, planned, standing, 0.1, limits, perception, moving, params);
  EXPECT_LT(backing.linear_mps, 0.0) << "backs away";
  EXPECT_GE(backing.linear_mps, -limits.max_linear_accel_mps2 * 0.1 - 1e-12) << "within limits";

  MovingParams never = params;
  never.reverse_fraction = 0.0;
  const Command no_reverse =
      tracker.avoid(pose, planned, standing, 0.1, limits, perception, moving, never);
  EXPECT_GE(no_reverse.linear_mps, 0.0) << "reverse_fraction 0: never backwards";

  // A wall 0.5 m behind (nearer than the radius plus kReverseStillMarginM): no backing into it.
  perception = walls;
  for (double y = -0.7; y <= 0.7; y += 0.1) add_still(-0.5, y);
  const Command blocked =
      tracker.avoid(pose, planned, standing, 0.1, limits, perception, moving, params);
  EXPECT_GE(blocked.linear_mps, 0.0) << "the way back is walled";
}

TEST(MovingMemory, AMovingReturnIsNotMarkedButItsRayStillClears) {
  ObstacleMemory memory;
  memory.reset(navigator_params());
  RangeReading r;
  r.range_m = 2.0;
  r.min_range_m = 0.05;
  r.max_range_m = 5.0;
  r.valid = true;
  const std::vector<RangeReading> scan{r};
  const std::vector<std::uint8_t> flagged{1};
  for (int i = 0; i < 6; ++i) memory.update(scan, Pose2D{}, 0.1, flagged);
  EXPECT_FALSE(memory.occupied(memory.cell_of(2.02, 0.02)));
  EXPECT_LT(memory.log_odds(memory.cell_of(1.0, 0.02)), 0.0);
  for (int i = 0; i < 6; ++i) memory.update(scan, Pose2D{}, 0.1);
  EXPECT_TRUE(memory.occupied(memory.cell_of(2.02, 0.02))) << "unflagged, it is marked";
}

}  // namespace
}  // namespace fuzzynav::core
