// The behaviours the issue names, for every planner where they apply (fake clock, tables).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::kPi;
using testing::make_input;
using testing::see;
using testing::shipped_config;
using testing::step_n;

class EveryPlanner : public ::testing::TestWithParam<PlannerKind> {
 protected:
  PlannerConfig config_ = shipped_config(GetParam());
  std::unique_ptr<Planner> planner_ = make_planner(config_);
  std::unique_ptr<LocalState> state_ = testing::local_state(*planner_);
};

INSTANTIATE_TEST_SUITE_P(Kinds, EveryPlanner,
                         ::testing::Values(PlannerKind::kFuzzy, PlannerKind::kApf,
                                           PlannerKind::kVfh),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST_P(EveryPlanner, ObstacleAheadLeftTurnsRight) {
  struct Row {
    double bearing_rad;
    double range_m;
  };
  for (const Row row : {Row{0.39, 0.55}, Row{0.39, 0.8}, Row{0.2, 0.7}}) {
    auto ring = empty_ring();
    see(ring, row.bearing_rad, row.range_m);
    const auto state = testing::local_state(*planner_);
    const PlannerOutput out = step_n(*planner_, make_input(ring, 10.0, 0.0, config_), *state, 5);
    EXPECT_EQ(out.status, PlannerStatus::kOk);
    EXPECT_LT(out.command.steering, -0.05)
        << "bearing " << row.bearing_rad << " range " << row.range_m;
    EXPECT_LT(out.command.angular_radps, 0.0);
  }
}

TEST_P(EveryPlanner, ClearLineOfSightHeadsForGoal) {
  struct Row {
    double gx, gy;
    int sign;  // expected turn direction
  };
  for (const Row row : {Row{10, 0, 0}, Row{5, 5, 1}, Row{5, -5, -1}, Row{-3, 1, 1}}) {
    const auto state = testing::local_state(*planner_);
    const auto ring = empty_ring();
    const PlannerOutput out =
        step_n(*planner_, make_input(ring, row.gx, row.gy, config_), *state, 10);
    EXPECT_EQ(out.status, PlannerStatus::kOk);
    EXPECT_EQ(out.diag.mode, PlannerMode::kGoalSeeking);
    if (row.sign == 0) {
      EXPECT_NEAR(out.command.angular_radps, 0.0, 1e-6);
      EXPECT_GT(out.command.linear_mps, 0.5 * config_.limits.max_linear_mps);
    } else {
      EXPECT_GT(row.sign * out.command.angular_radps, 0.1) << row.gx << "," << row.gy;
    }
  }
}

TEST_P(EveryPlanner, AllReadingsInvalidOrNanStopWithStatus) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int variant = 0; variant < 4; ++variant) {
    auto ring = empty_ring();
    for (RangeReading& r : ring) {
      if (variant == 0) r.valid = false;
      if (variant == 1) r.range_m = nan;
      if (variant == 2) r.bearing_rad = inf;
      if (variant == 3) r.range_m = 0.0;  // below min range
    }
    const auto state = testing::local_state(*planner_);
    state->last_command = Command{0.5, 0.3, 0.1};
    state->last_step_ns = 0;
    const PlannerOutput out = planner_->step(make_input(ring, 5, 0, config_), *state, 100'000'000);
    EXPECT_EQ(out.status, PlannerStatus::kInvalidInput) << variant;
    EXPECT_EQ(out.command.linear_mps, 0.0);
    EXPECT_EQ(out.command.angular_radps, 0.0);
    EXPECT_EQ(out.diag.mode, PlannerMode::kStopped);
    EXPECT_EQ(out.diag.invalid_readings, ring.size());
  }
  // No readings at all is invalid too.
  const std::vector<RangeReading> none;
  EXPECT_EQ(planner_->step(make_input(none, 5, 0, config_), *state_, 0).status,
            PlannerStatus::kInvalidInput);
}

TEST_P(EveryPlanner, BadPoseLimitsStaleAndNoGoalStop) {
  const auto ring = empty_ring();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Row {
    const char* what;
    void (*mutate)(PlannerInput&);
    PlannerStatus expected;
  };
  const Row rows[] = {
      {"pose nan", [](PlannerInput& in) { in.pose.x_m = std::nan(""); },
       PlannerStatus::kInvalidInput},
      {"heading inf",
       [](PlannerInput& in) { in.pose.theta_rad = std::numeric_limits<double>::infinity(); },
       PlannerStatus::kInvalidInput},
      {"goal nan", [](PlannerInput& in) { in.goal.y_m = std::nan(""); },
       PlannerStatus::kInvalidInput},
      {"speed limit 0", [](PlannerInput& in) { in.limits.max_linear_mps = 0; },
       PlannerStatus::kInvalidInput},
      {"radius nan", [](PlannerInput& in) { in.limits.radius_m = std::nan(""); },
       PlannerStatus::kInvalidInput},
      {"stale", [](PlannerInput& in) { in.inputs_stale = true; }, PlannerStatus::kStaleInput},
      {"no goal", [](PlannerInput& in) { in.goal.active = false; }, PlannerStatus::kNoGoal},
  };
  (void)nan;
  for (const Row& row : rows) {
    PlannerInput in = make_input(ring, 5, 0, config_);
    row.mutate(in);
    const auto state = testing::local_state(*planner_);
    const PlannerOutput out = planner_->step(in, *state, 0);
    EXPECT_EQ(out.status, row.expected) << row.what;
    EXPECT_EQ(out.command.linear_mps, 0.0) << row.what;
    EXPECT_EQ(out.command.angular_radps, 0.0) << row.what;
  }
}

TEST_P(EveryPlanner, NanReadingAmongGoodOnesIsIgnored) {
  auto ring = empty_ring();
  ring[3].range_m = std::numeric_limits<double>::quiet_NaN();
  const PlannerOutput out = step_n(*planner_, make_input(ring, 10, 0, config_), *state_, 3);
  EXPECT_EQ(out.status, PlannerStatus::kOk);
  EXPECT_EQ(out.diag.invalid_readings, 1U);
  EXPECT_EQ(out.diag.point_danger[3], 0.0F);
  EXPECT_TRUE(std::isfinite(out.command.linear_mps));
  EXPECT_GT(out.command.linear_mps, 0.0);
}

TEST_P(EveryPlanner, GoalReachedStops) {
  const auto ring = empty_ring();
  PlannerInput in = make_input(ring, 0.3, 0.2, config_);  // within the 0.5 m tolerance
  state_->last_command = Command{0.8, 0.5, 0.2};
  state_->last_step_ns = 0;
  const PlannerOutput out = planner_->step(in, *state_, 100'000'000);
  EXPECT_EQ(out.status, PlannerStatus::kGoalReached);
  EXPECT_EQ(out.command.linear_mps, 0.0);
  EXPECT_EQ(out.command.angular_radps, 0.0);
  EXPECT_NEAR(out.diag.goal_distance_m, std::hypot(0.3, 0.2), 1e-12);
}

TEST_P(EveryPlanner, CommandIsWithinLimitsAndFinite) {
  auto ring = empty_ring();
  see(ring, 0.0, 0.35);
  see(ring, 0.4, 0.4);
  see(ring, -1.2, 0.5);
  const auto state = testing::local_state(*planner_);
  for (int i = 0; i < 50; ++i) {
    const PlannerOutput out =
        planner_->step(make_input(ring, 8, -3, config_), *state, i * testing::kStepNs);
    ASSERT_TRUE(std::isfinite(out.command.linear_mps));
    ASSERT_TRUE(std::isfinite(out.command.angular_radps));
    EXPECT_GE(out.command.linear_mps, 0.0);
    EXPECT_LE(out.command.linear_mps, config_.limits.max_linear_mps);
    EXPECT_LE(std::abs(out.command.angular_radps), config_.limits.max_angular_radps + 1e-12);
    EXPECT_LE(std::abs(out.command.steering), 1.0);
  }
}

TEST(FuzzyPlanner, GoalBehindAWallRaisesGoalDangerousness) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  const auto planner = make_planner(config);
  // A wall across the way at x = 1.5 m, seen by the front readings, against none.
  auto walled = empty_ring(64);
  for (const RangeReading& r : std::vector<RangeReading>(walled)) {
    if (std::abs(r.bearing_rad) < 0.8) see(walled, r.bearing_rad, 1.5 / std::cos(r.bearing_rad));
  }
  const auto open = empty_ring(64);
  const auto s1 = testing::local_state(*planner);
  const auto s2 = testing::local_state(*planner);
  const PlannerOutput blocked = planner->step(make_input(walled, 6, 0, config), *s1, 0);
  const PlannerOutput visible = planner->step(make_input(open, 6, 0, config), *s2, 0);
  EXPECT_GT(blocked.diag.goal_danger, visible.diag.goal_danger + 0.4);
  EXPECT_LT(blocked.diag.goal_attention, visible.diag.goal_attention - 0.4);
  // A wall that is not across the way (beside it) does not raise it as much.
  auto beside = empty_ring(64);
  see(beside, kPi / 2, 1.0);
  const auto s3 = testing::local_state(*planner);
  const PlannerOutput side = planner->step(make_input(beside, 6, 0, config), *s3, 0);
  EXPECT_LT(side.diag.goal_danger, blocked.diag.goal_danger - 0.4);
  // And a barrier closer to the robot is at least as dangerous as one mid-way.
  auto near = empty_ring(64);
  see(near, 0.0, 0.6);
  auto middle = empty_ring(64);
  see(middle, 0.0, 3.0);
  const auto s4 = testing::local_state(*planner);
  const auto s5 = testing::local_state(*planner);
  EXPECT_GE(planner->step(make_input(near, 6, 0, config), *s4, 0).diag.goal_danger,
            planner->step(make_input(middle, 6, 0, config), *s5, 0).diag.goal_danger);
}

TEST(FuzzyPlanner, PointBehindHasLowDangerousness) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  const auto planner = make_planner(config);
  for (const double range_m : {0.35, 0.6, 1.0}) {
    auto behind = empty_ring();
    see(behind, kPi, range_m);
    auto ahead = empty_ring();
    see(ahead, 0.0, range_m);
    const auto s1 = testing::local_state(*planner);
    const auto s2 = testing::local_state(*planner);
    const PlannerOutput b = planner->step(make_input(behind, 5, 0, config), *s1, 0);
    const PlannerOutput a = planner->step(make_input(ahead, 5, 0, config), *s2, 0);
    EXPECT_LT(b.diag.point_danger[8], 0.25F) << range_m;  // reading 8 of 16 looks back
    EXPECT_GT(a.diag.point_danger[0], b.diag.point_danger[8] + 0.1F) << range_m;
  }
}

TEST(FuzzyPlanner, CorridorKeepsTheRobotCentred) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  const auto planner = make_planner(config);
  auto ring = empty_ring(32);
  for (const RangeReading& r : std::vector<RangeReading>(ring)) {
    const double s = std::sin(r.bearing_rad);
    if (std::abs(s) > 0.3) see(ring, r.bearing_rad, 0.5 / std::abs(s));  // walls at y = +-0.5
  }
  const auto state = testing::local_state(*planner);
  const PlannerOutput out = step_n(*planner, make_input(ring, 10, 0, config), *state, 5);
  EXPECT_EQ(out.status, PlannerStatus::kOk);
  EXPECT_NEAR(out.command.steering, 0.0, 0.05);
  EXPECT_GT(out.command.linear_mps, 0.0);
}

}  // namespace
}  // namespace fuzzynav::core
