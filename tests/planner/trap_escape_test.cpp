// Trap detection (stalled progress, spinning) and escape, fake clock; off in paper mode.
#include "core/planner/trap_escape.hpp"

#include <gtest/gtest.h>

#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::kStepNs;
using testing::make_input;
using testing::see;
using testing::shipped_config;

std::vector<RangeReading> u_trap() {
  auto ring = empty_ring(32);
  for (const RangeReading& r : std::vector<RangeReading>(ring)) {
    if (std::abs(r.bearing_rad) < 1.7) see(ring, r.bearing_rad, 0.7);
  }
  return ring;
}

TEST(TrapEscape, StalledProgressTriggersEscapeInEscapeModeOnly) {
  for (const TrapMode mode : {TrapMode::kEscape, TrapMode::kPaper}) {
    const PlannerConfig config = shipped_config(PlannerKind::kFuzzy, mode);
    const auto planner = make_planner(config);
    const auto ring = u_trap();
    const PlannerInput in = make_input(ring, 6.0, 0.0, config);  // the robot never moves
    const auto state = testing::local_state(*planner);
    const int stall_steps = static_cast<int>(config.trap.stall_time_s * 1e9 / kStepNs);
    PlannerOutput out;
    int first_trapped = -1;
    for (int i = 0; i <= stall_steps + 5; ++i) {
      out = planner->step(in, *state, i * kStepNs);
      if (out.status == PlannerStatus::kTrapped && first_trapped < 0) first_trapped = i;
    }
    if (mode == TrapMode::kEscape) {
      // Not before the stall time (unless spinning in place trips the spin limit first).
      EXPECT_GT(first_trapped, 0);
      EXPECT_LE(first_trapped, stall_steps + 1);
      EXPECT_EQ(out.status, PlannerStatus::kTrapped);
      EXPECT_EQ(out.diag.mode, PlannerMode::kEscaping);
      EXPECT_EQ(out.diag.trap_events, 1U);
      EXPECT_TRUE(state->escaping);
      EXPECT_NE(state->escape_side, 0);
    } else {
      EXPECT_EQ(first_trapped, -1);
      EXPECT_EQ(state->trap_events, 0U);
    }
  }
}

TEST(TrapEscape, ProgressPostponesDetection) {
  const PlannerConfig config = shipped_config(PlannerKind::kApf);
  const auto planner = make_planner(config);
  const auto ring = empty_ring();
  const auto state = planner->make_state();
  // The robot creeps towards the goal by more than progress_m every stall period.
  for (int i = 0; i < 400; ++i) {
    PlannerInput in = make_input(ring, 100.0, 0.0, config);
    in.pose.x_m = 0.05 * i;  // 0.5 m/s at 10 Hz
    EXPECT_NE(planner->step(in, *state, i * kStepNs).status, PlannerStatus::kTrapped) << i;
  }
}

// A perception with one wall point on the left at `clearance_m` and the goal ahead.
Perception wall_on_left(const PlannerConfig& config, double clearance_m, double goal_m) {
  Perception p{};
  p.goal_m = {goal_m, 0.0};
  p.goal_distance_m = goal_m;
  const double distance_m = clearance_m + config.limits.radius_m;
  p.points[0].position_m = {0.0, distance_m};
  p.points[0].distance_m = distance_m;
  p.points[0].clearance_m = clearance_m;
  p.points[0].angle_rad = testing::kPi / 2;
  p.point_count = 1;
  p.min_clearance_m = clearance_m;
  return p;
}

LocalMemory escaping_state(double trap_goal_distance_m) {
  LocalMemory state;
  state.escaping = true;
  state.escape_side = 1;
  state.escape_start_goal_distance_m = trap_goal_distance_m;
  state.escape_start_ns = 0;
  state.last_step_ns = 0;
  state.best_goal_distance_m = trap_goal_distance_m;
  state.trap_events = 1;
  return state;
}

TEST(TrapEscape, LeavesWhenCloserAndTheNearWayIsClear) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  PlannerInput in;
  in.limits = config.limits;
  Perception p = wall_on_left(config, 0.3, 5.0);
  // Closer than at the trap and nothing on the way: leave, with a fresh progress window.
  LocalMemory state = escaping_state(6.0);
  EXPECT_FALSE(update_trap(p, in, state, config.trap, 0.1, kStepNs, 0.1));
  EXPECT_FALSE(state.escaping);
  EXPECT_EQ(state.best_goal_distance_m, 5.0);
  EXPECT_EQ(state.best_progress_ns, kStepNs);
  // Closer but a point bars the near way: keep following.
  state = escaping_state(6.0);
  p.points[1].position_m = {0.5 * config.trap.leave_lookahead_m, 0.1};
  p.point_count = 2;
  EXPECT_TRUE(update_trap(p, in, state, config.trap, 0.1, 2 * kStepNs, 0.1));
  // A point on the way but beyond the look-ahead does not keep the robot following.
  p.points[1].position_m = {config.trap.leave_lookahead_m + 0.5, 0.1};
  EXPECT_FALSE(update_trap(p, in, state, config.trap, 0.1, 3 * kStepNs, 0.1));
  // Not closer than at the trap point by the leave margin: keep following.
  state = escaping_state(6.0);
  p.point_count = 1;
  p.goal_distance_m = 6.0 - 0.5 * config.trap.leave_margin_m;
  p.goal_m = {p.goal_distance_m, 0.0};
  EXPECT_TRUE(update_trap(p, in, state, config.trap, 0.1, 4 * kStepNs, 0.1));
}

TEST(TrapEscape, TimeoutAndLostBoundaryHandBackToThePlanner) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  PlannerInput in;
  in.limits = config.limits;
  const Perception p = wall_on_left(config, 0.3, 6.0);  // not closer: no leave
  LocalMemory state = escaping_state(6.0);
  const auto ns = [](double s) { return static_cast<std::int64_t>(s * 1e9); };
  EXPECT_TRUE(
      update_trap(p, in, state, config.trap, 0.1, ns(config.trap.escape_timeout_s - 1), 0.1));
  // Timed out: back to the planner on a fresh window (not the other side of the boundary).
  const std::int64_t late = ns(config.trap.escape_timeout_s + 1);
  EXPECT_FALSE(update_trap(p, in, state, config.trap, 0.1, late, 0.1));
  EXPECT_FALSE(state.escaping);
  EXPECT_EQ(state.best_progress_ns, late);
  // Lost the boundary: nothing within reach of the follower, back to the planner at once.
  state = escaping_state(6.0);
  const Perception open = wall_on_left(config, 10.0 * config.trap.follow_clearance_m, 6.0);
  EXPECT_FALSE(update_trap(open, in, state, config.trap, 0.1, kStepNs, 0.1));
  EXPECT_FALSE(state.escaping);
}

TEST(TrapEscape, StallInTheOpenStartsNoEscapeAndRepeatedTrapsAlternateSides) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  PlannerInput in;
  in.limits = config.limits;
  const auto ns = [](double s) { return static_cast<std::int64_t>(s * 1e9); };
  const double stall_s = config.trap.stall_time_s + 1;
  // No boundary near: the stall restarts the window instead of escaping.
  const Perception open = wall_on_left(config, 10.0 * config.trap.follow_clearance_m, 6.0);
  LocalMemory state;
  EXPECT_FALSE(update_trap(open, in, state, config.trap, 0.1, 0, 0.1));
  state.last_step_ns = 0;
  EXPECT_FALSE(update_trap(open, in, state, config.trap, 0.1, ns(stall_s), 0.1));
  EXPECT_EQ(state.trap_events, 0U);
  EXPECT_EQ(state.best_progress_ns, ns(stall_s));
  // A wall near: the same stall is a trap; after a hand-back the next trap takes the other side.
  const Perception wall = wall_on_left(config, 0.3, 6.0);
  EXPECT_TRUE(update_trap(wall, in, state, config.trap, 0.1, ns(2 * stall_s), 0.1));
  EXPECT_EQ(state.trap_events, 1U);
  const std::int8_t first_side = state.escape_side;
  EXPECT_NE(first_side, 0);
  const std::int64_t back = ns(2 * stall_s + config.trap.escape_timeout_s + 1);
  EXPECT_FALSE(update_trap(wall, in, state, config.trap, 0.1, back, 0.1));
  EXPECT_TRUE(update_trap(wall, in, state, config.trap, 0.1, back + ns(stall_s), 0.1));
  EXPECT_EQ(state.trap_events, 2U);
  EXPECT_EQ(state.escape_side, -first_side);
}

TEST(TrapEscape, BoundaryFollowingKeepsTheWallOnItsSide) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  Perception p{};
  // A wall on the left at 0.6 m (clearance ~0.29 m), nothing ahead.
  p.points[0].position_m = {0.0, 0.6};
  p.points[0].distance_m = 0.6;
  p.points[0].clearance_m = 0.6 - config.limits.radius_m;
  p.points[0].angle_rad = testing::kPi / 2;
  p.point_count = 1;
  LocalMemory state;
  state.escape_side = 1;
  const MotionRequest r = follow_boundary(p, state, config.trap, config.command);
  EXPECT_GT(r.speed_fraction, 0.0);
  EXPECT_LT(std::abs(r.steering), 0.3);  // roughly along the wall
  // The same wall with a blocked front: turn away from the wall (right), do not drive on.
  p.points[1].position_m = {0.5, 0.0};
  p.points[1].distance_m = 0.5;
  p.points[1].clearance_m = 0.5 - config.limits.radius_m;
  p.points[1].angle_rad = 0.0;
  p.point_count = 2;
  const MotionRequest blocked = follow_boundary(p, state, config.trap, config.command);
  EXPECT_LT(blocked.steering, -0.5);
  EXPECT_EQ(blocked.speed_fraction, 0.0);
}

}  // namespace
}  // namespace fuzzynav::core

namespace fuzzynav::core {
namespace {

// side_goal: while escaping, every planner heads for the goal turned by side_goal_angle_rad
// away to the escape side (+1 keeps the obstacle on the left: goal turned right), and the
// diagnostics still describe the real goal.
TEST(TrapEscape, SideGoalEscapeTurnsTheGoalToTheEscapeSide) {
  for (const PlannerKind kind : {PlannerKind::kFuzzy, PlannerKind::kApf, PlannerKind::kVfh}) {
    PlannerConfig config = shipped_config(kind, TrapMode::kEscape);
    ASSERT_EQ(config.trap.behaviour, EscapeBehaviour::kSideGoal);
    const auto planner = make_planner(config);
    auto ring = empty_ring(32);
    see(ring, 2.6, 0.8);  // a boundary behind on the left, so the escape goes on
    const PlannerInput in = make_input(ring, 6.0, 0.0, config);  // goal dead ahead
    for (const std::int8_t side : {std::int8_t{1}, std::int8_t{-1}}) {
      const auto state = testing::local_state(*planner);
      state->escaping = true;
      state->escape_side = side;
      state->escape_start_goal_distance_m = 6.0;  // not closer: no leave
      state->escape_start_ns = 0;
      state->best_goal_distance_m = 6.0;
      state->last_step_ns = 0;
      const PlannerOutput out = planner->step(in, *state, kStepNs);
      EXPECT_EQ(out.status, PlannerStatus::kTrapped) << to_string(kind);
      EXPECT_EQ(out.diag.mode, PlannerMode::kEscaping);
      EXPECT_LT(side * out.command.angular_radps, 0.0) << to_string(kind) << " side " << +side;
      EXPECT_EQ(out.diag.goal_distance_m, 6.0);
    }
  }
}

}  // namespace
}  // namespace fuzzynav::core
