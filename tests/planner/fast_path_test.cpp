// The fuzzy planner's shortcuts (results reused across inputs in the same flat regions of a
// rule base) against the reference path that evaluates every point: same commands and
// diagnostics to the last bit on random scans, and flat regions derived from the rules.
#include <gtest/gtest.h>

#include <random>

#include "core/planner/fuzzy_planner.hpp"
#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::kPi;
using testing::kStepNs;
using testing::shipped_config;

TEST(FuzzyFastPath, FlatRegionsComeFromTheRuleBaseTerms) {
  const FuzzyPlanner planner(shipped_config(PlannerKind::kFuzzy));
  // Level 1 distance: very_close's plateau [0, 0.05] and very_far's [1.2, 3] (range end).
  const auto& d = planner.flat_regions(0, 0);
  ASSERT_EQ(d.count, 2U);
  EXPECT_EQ(d.lo[0], 0.0);
  EXPECT_EQ(d.hi[0], 0.05);
  EXPECT_EQ(d.lo[1], 1.2);
  EXPECT_EQ(d.hi[1], 3.0);
  EXPECT_EQ(d.find(0.6), -1);
  EXPECT_EQ(d.find(2.0), 1);
  EXPECT_EQ(d.find(std::nan("")), -1);
  // Bearings behind the last vertices of far_right / far_left.
  const auto& a = planner.flat_regions(0, 1);
  ASSERT_EQ(a.count, 2U);
  EXPECT_EQ(a.hi[0], -1.8);
  EXPECT_EQ(a.lo[1], 1.8);
  // Level 2 danger: the plateaus of its five terms.
  EXPECT_EQ(planner.flat_regions(1, 0).count, 4U);
}

// A random scan: mounted sonars and centred beams, some seeing nothing, some invalid, noisy
// ranges from contact to beyond max range.
std::vector<RangeReading> random_scan(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<RangeReading> scan(n);
  for (std::size_t i = 0; i < n; ++i) {
    RangeReading& r = scan[i];
    r.bearing_rad = std::remainder(
        2.0 * kPi * (static_cast<double>(i) + 0.3 * u(rng)) / static_cast<double>(n), 2.0 * kPi);
    const double mount_m = i % 2 == 0 ? 0.15 : 0.0;
    r.mount_x_m = mount_m * std::cos(r.bearing_rad);
    r.mount_y_m = mount_m * std::sin(r.bearing_rad);
    r.min_range_m = 0.05;
    r.max_range_m = 5.0;
    r.cone_width_rad = i % 3 == 0 ? 0.0 : 0.44;
    r.range_m = 0.2 + 5.5 * u(rng) * u(rng);
    r.valid = u(rng) > 0.05;
  }
  return scan;
}

TEST(FuzzyFastPath, SameCommandsAsEvaluatingEveryPoint) {
  for (const TrapMode mode : {TrapMode::kPaper, TrapMode::kEscape}) {
    const PlannerConfig config = shipped_config(PlannerKind::kFuzzy, mode);
    const FuzzyPlanner fast(config);
    const FuzzyPlanner reference(config, FuzzyPlanner::Options{false});
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    PlannerState fast_state;
    PlannerState reference_state;
    for (int step = 0; step < 1500; ++step) {
      const auto scan = random_scan(rng, step % 3 == 0 ? 16 : (step % 3 == 1 ? 64 : 180));
      PlannerInput in;
      in.readings = scan;
      in.pose = {2.0 * u(rng), 2.0 * u(rng), kPi * u(rng)};
      in.goal = Goal{4.0 * u(rng), 4.0 * u(rng), 0.3, true};
      in.limits = config.limits;
      const std::int64_t now_ns = step * kStepNs;
      const PlannerOutput a = fast.step(in, fast_state, now_ns);
      const PlannerOutput b = reference.step(in, reference_state, now_ns);
      ASSERT_EQ(a.status, b.status) << step;
      ASSERT_EQ(a.command.linear_mps, b.command.linear_mps) << step;
      ASSERT_EQ(a.command.angular_radps, b.command.angular_radps) << step;
      ASSERT_EQ(a.command.steering, b.command.steering) << step;
      ASSERT_EQ(a.diag.max_danger, b.diag.max_danger) << step;
      ASSERT_EQ(a.diag.goal_danger, b.diag.goal_danger) << step;
      ASSERT_EQ(a.diag.goal_attention, b.diag.goal_attention) << step;
      ASSERT_EQ(a.diag.point_danger, b.diag.point_danger) << step;
    }
  }
}

}  // namespace
}  // namespace fuzzynav::core
