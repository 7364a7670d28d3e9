// Regressions of the fuzzer's findings (tests/fuzz/regressions/fuzz_planner_step): finite but
// extreme inputs that once hit undefined behaviour (float->int and int64 overflows). Every
// planner, in both modes, must answer with a finite command within the robot's limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::make_input;
using testing::see;
using testing::shipped_config;

struct Case {
  PlannerKind kind;
  TrapMode mode;
};

class ExtremeInput : public ::testing::TestWithParam<Case> {};

INSTANTIATE_TEST_SUITE_P(AllPlanners, ExtremeInput,
                         ::testing::Values(Case{PlannerKind::kFuzzy, TrapMode::kPaper},
                                           Case{PlannerKind::kFuzzy, TrapMode::kEscape},
                                           Case{PlannerKind::kApf, TrapMode::kPaper},
                                           Case{PlannerKind::kApf, TrapMode::kEscape},
                                           Case{PlannerKind::kVfh, TrapMode::kPaper},
                                           Case{PlannerKind::kVfh, TrapMode::kEscape}),
                         [](const auto& p) {
                           return std::string(to_string(p.param.kind)) +
                                  (p.param.mode == TrapMode::kPaper ? "_paper" : "_escape");
                         });

void expect_bounded(const PlannerOutput& out, const RobotLimits& limits) {
  ASSERT_TRUE(std::isfinite(out.command.linear_mps));
  ASSERT_TRUE(std::isfinite(out.command.angular_radps));
  ASSERT_TRUE(std::isfinite(out.command.steering));
  EXPECT_LE(std::abs(out.command.linear_mps), limits.max_linear_mps + 1e-12);
  EXPECT_LE(std::abs(out.command.angular_radps), limits.max_angular_radps + 1e-12);
  EXPECT_LE(std::abs(out.command.steering), 1.0);
}

TEST_P(ExtremeInput, HugeFiniteHeadingGivesABoundedCommand) {
  const PlannerConfig config = shipped_config(GetParam().kind, GetParam().mode);
  const auto planner = make_planner(config);
  auto ring = empty_ring(16);
  see(ring, 0.3, 0.9);
  for (const double theta : {1e300, -1e300, 3e9, -std::numeric_limits<double>::max()}) {
    PlannerInput in = make_input(ring, 5.0, 1.0, config);
    in.pose.theta_rad = theta;
    const auto state = planner->make_state();
    for (int i = 0; i < 5; ++i) {
      expect_bounded(planner->step(in, *state, i * testing::kStepNs), config.limits);
    }
  }
}

TEST_P(ExtremeInput, StampsAtTheInt64ExtremesGiveABoundedCommand) {
  const PlannerConfig config = shipped_config(GetParam().kind, GetParam().mode);
  const auto planner = make_planner(config);
  auto ring = empty_ring(16);
  see(ring, 0.0, 0.6);  // an obstacle ahead: the trap logic keeps its clocks running
  const PlannerInput in = make_input(ring, 5.0, 0.0, config);
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  const auto state = planner->make_state();
  for (const std::int64_t now : {kMin, kMin + 1, std::int64_t{0}, kMax, kMin, kMax}) {
    expect_bounded(planner->step(in, *state, now), config.limits);
  }
}

// Finding fuzz_planner_step-crash-8cfbe593 (regressions/fuzz_planner_step/
// subnormal_max_angular_radps): a subnormal turn-rate limit was accepted and the command
// exceeded it. Limits outside kRobotLimitBounds are refused; at the bounds' edges every limit
// holds exactly (no tolerance), for both drive types.
TEST_P(ExtremeInput, LimitsOutsideTheirBoundsAreRefused) {
  const PlannerConfig config = shipped_config(GetParam().kind, GetParam().mode);
  const auto planner = make_planner(config);
  auto ring = empty_ring(16);
  see(ring, 0.3, 0.9);
  const double subnormal = std::numeric_limits<double>::denorm_min();
  for (double RobotLimits::*field :
       {&RobotLimits::max_angular_radps, &RobotLimits::max_linear_mps,
        &RobotLimits::max_linear_accel_mps2, &RobotLimits::max_angular_accel_radps2,
        &RobotLimits::radius_m}) {
    for (const double bad : {subnormal, 1e-6, 1e9}) {
      PlannerInput in = make_input(ring, 5.0, 1.0, config);
      in.limits.*field = bad;
      const auto state = planner->make_state();
      const PlannerOutput out = planner->step(in, *state, 0);
      EXPECT_EQ(out.status, PlannerStatus::kInvalidInput) << bad;
      EXPECT_EQ(out.command.linear_mps, 0.0);
      EXPECT_EQ(out.command.angular_radps, 0.0);
    }
  }
}

TEST_P(ExtremeInput, LimitsAtTheirLowerBoundsHoldExactly) {
  const PlannerConfig config = shipped_config(GetParam().kind, GetParam().mode);
  const auto planner = make_planner(config);
  const RobotLimitBounds& b = kRobotLimitBounds;
  for (const DriveType drive : {DriveType::kDifferential, DriveType::kAckermann}) {
    RobotLimits lim;
    lim.radius_m = b.radius_m.min;
    lim.max_linear_mps = b.max_linear_mps.min;
    lim.max_angular_radps = b.max_angular_radps.min;
    lim.max_linear_accel_mps2 = b.max_linear_accel_mps2.max;  // reach the limits at once
    lim.max_angular_accel_radps2 = b.max_angular_accel_radps2.max;
    lim.drive = drive;
    lim.wheelbase_m = b.wheelbase_m.min;
    lim.max_steer_rad = b.max_steer_rad.max;
    ASSERT_TRUE(limits_valid(lim));
    for (const double gy : {-3.0, -0.2, 0.0, 0.3, 4.0}) {
      auto ring = empty_ring(16);
      PlannerInput in = make_input(ring, 2.0, gy, config);
      in.limits = lim;
      const auto state = planner->make_state();
      for (int i = 0; i < 20; ++i) {
        const PlannerOutput out = planner->step(in, *state, i * testing::kStepNs);
        EXPECT_LE(std::abs(out.command.linear_mps), lim.max_linear_mps) << i;
        EXPECT_LE(std::abs(out.command.angular_radps), lim.max_angular_radps) << i;
      }
    }
  }
}

}  // namespace
}  // namespace fuzzynav::core
