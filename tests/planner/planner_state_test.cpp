// Planner states: made by their planner, refused by any other, and the caller's hooks
// (new_goal, stopped, reset) on them; what each kind of state weighs.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdio>
#include <string>

#include "core/planner/fuzzy_planner.hpp"
#include "core/planner/navigator.hpp"
#include "core/planner/vfh_planner.hpp"
#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::kStepNs;
using testing::local_state;
using testing::make_input;
using testing::see;
using testing::shipped_config;

constexpr PlannerKind kKinds[] = {PlannerKind::kFuzzy, PlannerKind::kApf, PlannerKind::kVfh};

void expect_same_command(const PlannerOutput& a, const PlannerOutput& b, int step) {
  EXPECT_EQ(a.status, b.status) << step;
  EXPECT_EQ(a.command.linear_mps, b.command.linear_mps) << step;
  EXPECT_EQ(a.command.angular_radps, b.command.angular_radps) << step;
  EXPECT_EQ(a.command.steering, b.command.steering) << step;
}

// An obstacle ahead on the left, the goal beyond it.
std::vector<RangeReading> scene() {
  auto ring = empty_ring(16);
  see(ring, 0.4, 0.9);
  see(ring, 0.0, 1.6);
  return ring;
}

TEST(PlannerState, AStateMadeByAnotherPlannerGivesAStopAndIsLeftAsItWas) {
  for (const TrapMode mode : {TrapMode::kEscape, TrapMode::kNavigator}) {
    for (const PlannerKind maker_kind : kKinds) {
      for (const PlannerKind stepper_kind : kKinds) {
        const PlannerConfig config = shipped_config(maker_kind, mode);
        const auto maker = make_planner(config);
        // Another instance, even of the same kind and configuration, is another planner.
        const auto stepper = make_planner(shipped_config(stepper_kind, mode));
        ASSERT_NE(maker->id(), stepper->id());
        const auto ring = scene();
        const PlannerInput in = make_input(ring, 6.0, 0.0, config);
        const auto state = maker->make_state();
        const auto twin = maker->make_state();
        EXPECT_TRUE(maker->owns(*state));
        EXPECT_FALSE(stepper->owns(*state));
        for (int i = 0; i < 3; ++i) {
          (void)maker->step(in, *state, i * kStepNs);
          (void)maker->step(in, *twin, i * kStepNs);
        }
        const PlannerOutput refused = stepper->step(in, *state, 3 * kStepNs);
        EXPECT_EQ(refused.status, PlannerStatus::kInvalidInput);
        EXPECT_EQ(refused.command.linear_mps, 0.0);
        EXPECT_EQ(refused.command.angular_radps, 0.0);
        EXPECT_EQ(refused.command.steering, 0.0);
        EXPECT_EQ(refused.diag.mode, PlannerMode::kStopped);
        // Neither the step nor the hooks of the other planner touched it.
        stepper->new_goal(*state, in.goal, 3 * kStepNs);
        stepper->stopped(*state);
        stepper->reset(*state);
        for (int i = 3; i < 8; ++i) {
          expect_same_command(maker->step(in, *state, i * kStepNs),
                              maker->step(in, *twin, i * kStepNs), i);
        }
      }
    }
  }
}

TEST(PlannerState, NewGoalRestartsTheProgressWindowAndStoppedRampsUpFromRest) {
  for (const PlannerKind kind : kKinds) {
    const PlannerConfig config = shipped_config(kind, TrapMode::kEscape);
    const auto planner = make_planner(config);
    const auto ring = scene();
    const PlannerInput in = make_input(ring, 6.0, 0.0, config);
    const auto state = local_state(*planner);
    PlannerOutput out;
    for (int i = 0; i < 20; ++i) out = planner->step(in, *state, i * kStepNs);
    ASSERT_GT(out.command.linear_mps, 0.0) << to_string(kind);
    ASSERT_LT(state->best_goal_distance_m, 1e299);
    planner->new_goal(*state, in.goal, 42);
    EXPECT_EQ(state->best_goal_distance_m, 1e300);
    EXPECT_EQ(state->best_progress_ns, 42);
    EXPECT_EQ(state->last_step_ns, 19 * kStepNs) << "only the progress window is new";

    planner->stopped(*state);
    EXPECT_EQ(state->last_command.linear_mps, 0.0);
    EXPECT_EQ(state->last_command.angular_radps, 0.0);
    const PlannerOutput next = planner->step(in, *state, 20 * kStepNs);
    EXPECT_LE(next.command.linear_mps, config.limits.max_linear_accel_mps2 * 0.1 + 1e-12)
        << to_string(kind) << ": accelerates from rest";
  }
}

TEST(PlannerState, ResetForgetsEverythingAsAFreshState) {
  for (const TrapMode mode : {TrapMode::kPaper, TrapMode::kEscape, TrapMode::kNavigator}) {
    for (const PlannerKind kind : kKinds) {
      const PlannerConfig config = shipped_config(kind, mode);
      const auto planner = make_planner(config);
      auto ring = empty_ring(32);
      for (const RangeReading& r : std::vector<RangeReading>(ring)) {
        if (std::abs(r.bearing_rad) < 1.7) see(ring, r.bearing_rad, 0.7);  // a U-shaped trap
      }
      const PlannerInput in = make_input(ring, 6.0, 0.0, config);
      const auto used = planner->make_state();
      for (int i = 0; i < 150; ++i) (void)planner->step(in, *used, i * kStepNs);  // trapped
      planner->reset(*used);
      const auto fresh = planner->make_state();
      for (int i = 0; i < 150; ++i) {
        const std::int64_t now_ns = (1000 + i) * kStepNs;
        const PlannerOutput a = planner->step(in, *used, now_ns);
        const PlannerOutput b = planner->step(in, *fresh, now_ns);
        expect_same_command(a, b, i);
        EXPECT_EQ(a.diag.trap_events, b.diag.trap_events) << i;
        EXPECT_EQ(a.diag.point_danger, b.diag.point_danger) << i;
        if (::testing::Test::HasFailure()) {
          FAIL() << to_string(kind) << ", mode " << to_string(mode);
        }
      }
    }
  }
}

// Heap bytes in use by the process (glibc's count; 0 under a sanitizer's allocator).
std::size_t heap_in_use() {
  return mallinfo2().uordblks;
}

// The sizes local_state.hpp states (sizeof, and what make_state() allocates in all, printed);
// only mode navigator carries the navigation memory.
TEST(PlannerState, SizesPerKindAndMode) {
  std::printf("sizeof LocalState (APF) %zu B, VfhPlanner::State %zu B, FuzzyPlanner::State %zu B\n",
              sizeof(LocalState), sizeof(VfhPlanner::State), sizeof(FuzzyPlanner::State));
  EXPECT_LT(sizeof(LocalState), 7U * 1024U);
  EXPECT_LT(sizeof(VfhPlanner::State), 7U * 1024U);
  EXPECT_LT(sizeof(FuzzyPlanner::State), 26U * 1024U);
  for (const TrapMode mode : {TrapMode::kPaper, TrapMode::kEscape, TrapMode::kNavigator}) {
    for (const PlannerKind kind : kKinds) {
      const auto planner = make_planner(shipped_config(kind, mode));
      const std::size_t before = heap_in_use();
      const auto state = local_state(*planner);
      std::printf("%s, mode %s: make_state() allocates %zu B\n",
                  std::string(to_string(kind)).c_str(), std::string(to_string(mode)).c_str(),
                  heap_in_use() - before);
      EXPECT_EQ(state->navigation != nullptr, mode == TrapMode::kNavigator) << to_string(kind);
      EXPECT_EQ(dynamic_cast<FuzzyPlanner::State*>(state.get()) != nullptr,
                kind == PlannerKind::kFuzzy);
      EXPECT_EQ(dynamic_cast<VfhPlanner::State*>(state.get()) != nullptr,
                kind == PlannerKind::kVfh);
    }
  }
}

}  // namespace
}  // namespace fuzzynav::core
