// The real-time path: zero heap allocations per step, for every planner and every branch
// (avoidance, goal seeking, trap escape, stops), with a fake clock.
#include <gtest/gtest.h>

#include "tests/planner/planner_test_support.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::kStepNs;
using testing::make_input;
using testing::see;
using testing::shipped_config;

class RealTime : public ::testing::TestWithParam<PlannerKind> {};

INSTANTIATE_TEST_SUITE_P(Kinds, RealTime,
                         ::testing::Values(PlannerKind::kFuzzy, PlannerKind::kApf,
                                           PlannerKind::kVfh),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST_P(RealTime, ZeroAllocationsPerStep) {
  const PlannerConfig config = shipped_config(GetParam(), TrapMode::kEscape);
  const auto planner = make_planner(config);
  // A U-shaped trap ahead: avoidance first, then (no progress) the escape branch.
  auto ring = empty_ring(180);
  for (const RangeReading& r : std::vector<RangeReading>(ring)) {
    if (std::abs(r.bearing_rad) < 1.6) see(ring, r.bearing_rad, 0.8);
  }
  auto invalid = empty_ring(16);
  for (RangeReading& r : invalid) r.valid = false;
  PlannerInput in = make_input(ring, 6.0, 0.0, config);
  PlannerInput bad = make_input(invalid, 6.0, 0.0, config);
  const auto state = planner->make_state();
  (void)planner->step(in, *state, 0);  // warm up outside the scope (nothing should be lazy)

  std::uint32_t trapped = 0;
  const fuzzynav::testing::AllocationScope scope;
  for (int i = 1; i <= 2000; ++i) {
    const PlannerOutput out = planner->step(i % 97 == 0 ? bad : in, *state, i * kStepNs);
    trapped += out.status == PlannerStatus::kTrapped ? 1U : 0U;
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_GT(trapped, 0U) << "the escape branch was not exercised";
}

}  // namespace
}  // namespace fuzzynav::core
