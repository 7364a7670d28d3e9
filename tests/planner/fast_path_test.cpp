// The fuzzy planner's shortcuts (results reused across inputs in the same flat regions of a
// rule base, per-reading memory across steps in FuzzyPlanner::State) against the reference
// path that evaluates every point: same commands and diagnostics to the last bit on random
// scans, fixed sensor layouts with noise and static scenes; the memory read back and refused
// to another planner; flat regions and the goal unit's barrier box derived from the rules.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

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

// Every output bit the planner produces.
void expect_same(const PlannerOutput& a, const PlannerOutput& b, int step) {
  ASSERT_EQ(a.status, b.status) << step;
  ASSERT_EQ(a.command.linear_mps, b.command.linear_mps) << step;
  ASSERT_EQ(a.command.angular_radps, b.command.angular_radps) << step;
  ASSERT_EQ(a.command.steering, b.command.steering) << step;
  ASSERT_EQ(a.diag.max_danger, b.diag.max_danger) << step;
  ASSERT_EQ(a.diag.goal_danger, b.diag.goal_danger) << step;
  ASSERT_EQ(a.diag.goal_attention, b.diag.goal_attention) << step;
  ASSERT_EQ(a.diag.mode, b.diag.mode) << step;
  ASSERT_EQ(a.diag.point_danger, b.diag.point_danger) << step;
}

// A rule file of the shipped set with `from` replaced by `to`, written to the test's folder as
// prefix + name (tests that ctest runs in parallel use different prefixes).
std::string edited_rules(const std::string& name, const std::string& from, const std::string& to,
                         const std::string& prefix = "edited_") {
  std::ifstream in(std::string(FUZZYNAV_SOURCE_DIR) + "/config/rules/" + name);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  const std::string path = std::string(FUZZYNAV_BINARY_DIR) + "/" + prefix + name;
  std::ofstream(path) << s;
  return path;
}

TEST(FuzzyFastPath, BarrierBoxComesFromTheGoalRules) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  // Shipped: blocking / near offsets (near ends at 0.4; blocking reaches the range start),
  // positions from near_robot's start to near_goal's end.
  const FuzzyPlanner::BarrierBox box = FuzzyPlanner(config).barrier_box();
  EXPECT_EQ(box.lo[0], -kInf);
  EXPECT_EQ(box.hi[0], 0.4);
  EXPECT_EQ(box.lo[1], -0.05);
  EXPECT_EQ(box.hi[1], 1.1);
  // (clear reaches the range end: were its rules, which conclude the floor term "low", counted,
  // hi[0] would be infinite.) Moving the terms' ends moves the box.
  config.fuzzy.goal_level1_rules =
      edited_rules("goal_level1.fll", "term: near Triangle 0.000 0.150 0.400",
                   "term: near Triangle 0.000 0.150 0.700");
  EXPECT_EQ(FuzzyPlanner(config).barrier_box().hi[0], 0.7);
  config.fuzzy.goal_level1_rules =
      edited_rules("goal_level1.fll", "term: near_goal Trapezoid 0.650 0.850 1.000 1.100",
                   "term: near_goal Trapezoid 0.650 0.850 1.000 1.050");
  EXPECT_EQ(FuzzyPlanner(config).barrier_box().hi[1], 1.05);
}

// Each rule file is imported once, and the errors still name the file and the line: one the
// importer refuses (an unknown term class) and one the compiler refuses (a Function term).
TEST(FuzzyFastPath, BadRuleFilesNameTheirFileAndLine) {
  PlannerConfig config = shipped_config(PlannerKind::kFuzzy);
  for (const char* term : {"term: near Blob 1 2", "term: near Function x*x"}) {
    config.fuzzy.goal_level1_rules =
        edited_rules("goal_level1.fll", "term: near Triangle 0.000 0.150 0.400", term, "bad_");
    try {
      const FuzzyPlanner planner(config);
      ADD_FAILURE() << "loaded with " << term;
    } catch (const fuzzy::LoadError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(config.fuzzy.goal_level1_rules + ":16: ", 0), 0U) << what;
    }
  }
}

// Sonar rings that stay fixed on the robot (bearings repeat every step, so the per-reading
// memory hits): noisy ranges, some steps repeating the last scan exactly (a stopped robot),
// a robot that drives and turns.
TEST(FuzzyFastPath, FixedSensorsAndStaticScenesGiveTheReferenceBits) {
  for (const TrapMode mode : {TrapMode::kPaper, TrapMode::kEscape}) {
    const PlannerConfig config = shipped_config(PlannerKind::kFuzzy, mode);
    const FuzzyPlanner fast(config);
    const FuzzyPlanner reference(config, FuzzyPlanner::Options{false});
    for (const std::size_t n : {16U, 64U, 180U}) {
      std::mt19937_64 rng(7 + n);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      auto layout = random_scan(rng, n);
      for (RangeReading& r : layout) r.valid = true;
      auto scan = layout;
      const auto fast_state = fast.make_state();
      const auto reference_state = reference.make_state();
      Pose2D pose{0.0, 0.0, 0.0};
      for (int step = 0; step < 300; ++step) {
        if (step % 5 != 4) {  // every 5th step: the same scan again
          for (std::size_t i = 0; i < n; ++i) {
            // Around the layout's range, with far points (flat in the distance) and near ones.
            scan[i].range_m = std::max(0.06, layout[i].range_m + 0.05 * (u(rng) - 0.5));
            scan[i].valid = u(rng) > 0.02;
          }
          pose.x_m += 0.02 * u(rng);
          pose.theta_rad += 0.1 * (u(rng) - 0.5);
        }
        PlannerInput in;
        in.readings = scan;
        in.pose = pose;
        in.goal = Goal{5.0, 1.0, 0.3, true};
        in.limits = config.limits;
        const std::int64_t now_ns = step * kStepNs;
        expect_same(fast.step(in, *fast_state, now_ns),
                    reference.step(in, *reference_state, now_ns), step);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

// The per-reading memory is filled with level 1's and 2's results and read back: a forged
// entry for exactly the current inputs shows up in the output (which is how the test knows
// the shortcut is taken). The memory belongs to the planner that made the state: a planner
// with other rules refuses it, and leaves it as it was.
TEST(FuzzyFastPath, PerReadingMemoryIsUsedAndBelongsToOnePlanner) {
  PlannerConfig config = shipped_config(PlannerKind::kFuzzy, TrapMode::kPaper);
  const FuzzyPlanner planner(config);
  auto ring = testing::empty_ring(16);
  testing::see(ring, 0.0, 0.9);
  const PlannerInput in = testing::make_input(ring, 6.0, 0.0, config);
  const auto made = planner.make_state();
  auto& state = dynamic_cast<FuzzyPlanner::State&>(*made);
  const PlannerOutput first = planner.step(in, state, 0);
  const FuzzyPlanner::Evaluation& level1 = state.evaluations[0][0];
  EXPECT_EQ(static_cast<float>(level1.out), first.diag.point_danger[0]);
  EXPECT_EQ(level1.in[0], 0.9 - config.limits.radius_m);
  EXPECT_EQ(state.evaluations[0][1].in[0], level1.out);  // level 2 reads level 1's danger

  const auto twin_made = planner.make_state();  // the same history as `state`
  auto& forged = dynamic_cast<FuzzyPlanner::State&>(*twin_made);
  (void)planner.step(in, forged, 0);
  forged.evaluations[0][0].out = 0.5;
  EXPECT_EQ(planner.step(in, forged, kStepNs).diag.point_danger[0], 0.5F);
  EXPECT_EQ(planner.step(in, state, kStepNs).diag.point_danger[0], first.diag.point_danger[0]);

  // Other level-1 rules: that planner refuses the state (a stop), and gives its own results
  // only with a state of its own.
  config.fuzzy.level1_rules = edited_rules(
      "obstacle_level1.fll", "distance is far and angle is forward then danger is safe",
      "distance is far and angle is forward then danger is dangerous");
  const FuzzyPlanner other(config);
  const PlannerOutput refused = other.step(in, state, 2 * kStepNs);
  EXPECT_EQ(refused.status, PlannerStatus::kInvalidInput);
  EXPECT_EQ(refused.command.linear_mps, 0.0);
  EXPECT_EQ(refused.command.angular_radps, 0.0);
  EXPECT_EQ(refused.diag.mode, PlannerMode::kStopped);
  EXPECT_NE(other.step(in, *other.make_state(), 0).diag.point_danger[0],
            first.diag.point_danger[0]);
  // The refused step left the state as it was: the owner goes on as without it.
  const auto reference_made = planner.make_state();
  (void)planner.step(in, *reference_made, 0);
  (void)planner.step(in, *reference_made, kStepNs);
  expect_same(planner.step(in, state, 2 * kStepNs), planner.step(in, *reference_made, 2 * kStepNs),
              0);
}

TEST(FuzzyFastPath, SameCommandsAsEvaluatingEveryPoint) {
  for (const TrapMode mode : {TrapMode::kPaper, TrapMode::kEscape}) {
    const PlannerConfig config = shipped_config(PlannerKind::kFuzzy, mode);
    const FuzzyPlanner fast(config);
    const FuzzyPlanner reference(config, FuzzyPlanner::Options{false});
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto fast_state = fast.make_state();
    const auto reference_state = reference.make_state();
    for (int step = 0; step < 1500; ++step) {
      const auto scan = random_scan(rng, step % 3 == 0 ? 16 : (step % 3 == 1 ? 64 : 180));
      PlannerInput in;
      in.readings = scan;
      in.pose = {2.0 * u(rng), 2.0 * u(rng), kPi * u(rng)};
      in.goal = Goal{4.0 * u(rng), 4.0 * u(rng), 0.3, true};
      in.limits = config.limits;
      const std::int64_t now_ns = step * kStepNs;
      expect_same(fast.step(in, *fast_state, now_ns), reference.step(in, *reference_state, now_ns),
                  step);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

}  // namespace
}  // namespace fuzzynav::core
