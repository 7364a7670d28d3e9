// One planner stepped by many threads at once, each with its own states (the simulator's
// parallel episodes, a daemon's robots): the planner is immutable, all scratch is in the
// states, so every thread gets the commands one thread alone gets, and none is refused.
// Also run under ThreadSanitizer (the tsan preset).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <latch>
#include <random>
#include <thread>
#include <vector>

#include "tests/planner/planner_test_support.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::kStepNs;
using testing::make_input;
using testing::shipped_config;

constexpr int kThreads = 32;
constexpr int kSteps = 150;

struct Step {
  Command command;
  PlannerStatus status = PlannerStatus::kNoGoal;
  double max_danger = 0.0;
};

// Robot `robot`'s run: its own scene (obstacle ranges and noise from its seed), the robot
// creeping towards the goal.
std::vector<Step> run(const Planner& planner, const PlannerConfig& config, int robot) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(robot) + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto layout = empty_ring(16);
  for (RangeReading& r : layout) r.range_m = 0.5 + 4.0 * u(rng);
  auto scan = layout;
  PlannerInput in = make_input(scan, 6.0, 1.0 - 0.1 * robot, config);
  const auto state = planner.make_state();
  std::vector<Step> steps;
  steps.reserve(kSteps);
  for (int i = 0; i < kSteps; ++i) {
    for (std::size_t k = 0; k < scan.size(); ++k) {
      scan[k].range_m = layout[k].range_m + 0.02 * (u(rng) - 0.5);
    }
    in.pose.x_m = 0.01 * i;
    const PlannerOutput out = planner.step(in, *state, i * kStepNs);
    steps.push_back({out.command, out.status, out.diag.max_danger});
  }
  return steps;
}

class PlannerThreads : public ::testing::TestWithParam<TrapMode> {};

INSTANTIATE_TEST_SUITE_P(Modes, PlannerThreads,
                         ::testing::Values(TrapMode::kPaper, TrapMode::kEscape,
                                           TrapMode::kNavigator),
                         [](const auto& p) {
                           return p.param == TrapMode::kPaper    ? std::string("paper")
                                  : p.param == TrapMode::kEscape ? std::string("escape")
                                                                 : std::string("navigator");
                         });

TEST_P(PlannerThreads, ThirtyTwoThreadsStepOneFuzzyPlannerAsOneThreadDoes) {
  const PlannerConfig config = shipped_config(PlannerKind::kFuzzy, GetParam());
  const auto planner = make_planner(config);
  std::vector<std::vector<Step>> alone(kThreads);
  for (int robot = 0; robot < kThreads; ++robot) alone[robot] = run(*planner, config, robot);

  std::vector<std::vector<Step>> together(kThreads);
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int robot = 0; robot < kThreads; ++robot) {
    threads.emplace_back([&, robot] {
      start.arrive_and_wait();  // all at once
      together[robot] = run(*planner, config, robot);
    });
  }
  for (std::thread& t : threads) t.join();

  int planned = 0;
  for (int robot = 0; robot < kThreads; ++robot) {
    ASSERT_EQ(together[robot].size(), alone[robot].size());
    for (int i = 0; i < kSteps; ++i) {
      const Step& a = alone[robot][i];
      const Step& b = together[robot][i];
      ASSERT_NE(b.status, PlannerStatus::kNoRuleFired) << "robot " << robot << " step " << i;
      ASSERT_EQ(b.status, a.status) << "robot " << robot << " step " << i;
      ASSERT_EQ(b.command.linear_mps, a.command.linear_mps) << "robot " << robot << " step " << i;
      ASSERT_EQ(b.command.angular_radps, a.command.angular_radps) << robot << " " << i;
      ASSERT_EQ(b.command.steering, a.command.steering) << robot << " " << i;
      ASSERT_EQ(b.max_danger, a.max_danger) << robot << " " << i;
      planned += a.status == PlannerStatus::kOk || a.status == PlannerStatus::kTrapped ? 1 : 0;
    }
  }
  EXPECT_GT(planned, kThreads * kSteps / 2) << "the runs were planned, not stopped";
}

}  // namespace
}  // namespace fuzzynav::core
