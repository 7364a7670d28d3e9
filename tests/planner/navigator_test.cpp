// mode navigator: the obstacle memory on hand-made scans (marking, clearing, decay, rolling),
// the way search on small grids (a wall with a gap, a closed box), and the planner step in the
// new mode (a subgoal in the gap, no_path in a box, zero allocations over 10,000 steps).
#include "core/planner/navigator.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "tests/planner/planner_test_support.hpp"
#include "tests/support/alloc_counter.hpp"

namespace fuzzynav::core {
namespace {

using testing::empty_ring;
using testing::kPi;
using testing::kStepNs;
using testing::make_input;
using testing::shipped_config;

const std::vector<RangeReading> kNoReadings;  // make_input's readings, replaced by each test

NavigatorParams params() {
  return shipped_config(PlannerKind::kFuzzy, TrapMode::kNavigator).navigator;
}

RangeReading beam(double bearing_rad, double range_m, double max_range_m = 5.0) {
  RangeReading r;
  r.bearing_rad = bearing_rad;
  r.range_m = range_m;
  r.min_range_m = 0.05;
  r.max_range_m = max_range_m;
  r.cone_width_rad = 0.0;
  r.valid = true;
  return r;
}

class Memory : public ::testing::Test {
 protected:
  void SetUp() override { memory.reset(params()); }
  CellIndex at(double x, double y) const { return memory.cell_of(x, y); }
  ObstacleMemory memory;
};

TEST_F(Memory, ABeamMarksItsEndAndFreesItsRay) {
  const std::vector<RangeReading> scan{beam(0.0, 2.0)};
  memory.update(scan, Pose2D{}, 0.1);
  EXPECT_FALSE(memory.occupied(at(2.0, 0.0))) << "one return is not yet an obstacle";
  memory.update(scan, Pose2D{}, 0.1);
  EXPECT_TRUE(memory.occupied(at(2.02, 0.02)));
  EXPECT_LT(memory.log_odds(at(1.0, 0.02)), 0.0) << "the ray is free";
  EXPECT_EQ(memory.log_odds(at(1.0, 1.0)), 0.0) << "off the ray: unknown";
  EXPECT_FALSE(memory.occupied(at(2.5, 0.02))) << "beyond the return: unknown";
}

TEST_F(Memory, AMaxRangeReadingClearsWhatWasThere) {
  const std::vector<RangeReading> hit{beam(0.0, 2.0)};
  for (int i = 0; i < 4; ++i) memory.update(hit, Pose2D{}, 0.1);
  ASSERT_TRUE(memory.occupied(at(2.02, 0.02)));
  const std::vector<RangeReading> nothing{beam(0.0, 5.0)};  // max range: nothing within reach
  for (int i = 0; i < 6; ++i) memory.update(nothing, Pose2D{}, 0.1);
  EXPECT_FALSE(memory.occupied(at(2.02, 0.02)));
  EXPECT_LT(memory.log_odds(at(2.02, 0.02)), 0.0);
}

TEST_F(Memory, ASonarMarksTheInnerArcAndFreesTheCone) {
  RangeReading sonar = beam(0.0, 2.05);  // the arc runs through the middle of cells x = 2.0..2.1
  sonar.cone_width_rad = 0.44;           // 25 degrees
  const std::vector<RangeReading> scan{sonar};
  for (int i = 0; i < 10; ++i) memory.update(scan, Pose2D{}, 0.1);
  EXPECT_TRUE(memory.occupied(at(2.05, 0.02))) << "the axis of the arc";
  EXPECT_FALSE(memory.occupied(at(2.05 * std::cos(0.21), 2.05 * std::sin(0.21))))
      << "the arc's edge: a return may come from anywhere on it, so one view does not make a "
         "wall of the whole arc";
  EXPECT_LT(memory.log_odds(at(1.0, 0.15)), 0.0) << "inside the cone: free";
}

TEST_F(Memory, ACloseSonarReturnIsMarkedToo) {
  // Near the sensor a cone's arc spans less than a cell: its axis must still mark the cell
  // (with sub-rays only at the two edges, whose weight is 0, nothing near would ever be an
  // obstacle, and a dropout beside a wall then hides the wall from the governor).
  RangeReading sonar = beam(0.0, 0.15);
  sonar.cone_width_rad = 0.4363;  // 25 degrees
  sonar.mount_x_m = 0.2;
  const std::vector<RangeReading> scan{sonar};
  for (int i = 0; i < 4; ++i) memory.update(scan, Pose2D{}, 0.1);
  EXPECT_TRUE(memory.occupied(at(0.35, 0.0)));
}

TEST_F(Memory, ObstaclesFadeWhenUnseenAndTheWindowRolls) {
  const std::vector<RangeReading> hit{beam(0.0, 2.0)};
  for (int i = 0; i < 4; ++i) memory.update(hit, Pose2D{}, 0.1);
  ASSERT_TRUE(memory.occupied(at(2.02, 0.02)));
  const std::vector<RangeReading> none;  // nothing seen: only time passes
  const double decay_s = params().decay_time_s;
  for (double t = 0.0; t < 0.5 * decay_s; t += 0.5) memory.update(none, Pose2D{}, 0.5);
  EXPECT_TRUE(memory.occupied(at(2.02, 0.02))) << "kept for a while";
  for (double t = 0.0; t < decay_s; t += 0.5) memory.update(none, Pose2D{}, 0.5);
  EXPECT_FALSE(memory.occupied(at(2.02, 0.02))) << "a thing that moved away is no wall";

  for (int i = 0; i < 4; ++i) memory.update(hit, Pose2D{}, 0.1);
  ASSERT_TRUE(memory.occupied(at(2.02, 0.02)));
  Pose2D far;
  far.x_m = -10.0;  // the cell leaves the window
  memory.update(none, far, 0.1);
  Pose2D back;
  memory.update(none, back, 0.1);
  EXPECT_FALSE(memory.occupied(at(2.02, 0.02)));
}

// What the live view is given of the memory: the occupied cells' centres, every one while they
// fit, evenly thinned when they do not.
TEST_F(Memory, OccupiedCellsAreListedAndThinnedEvenlyWhenTheyDoNotFit) {
  const double res = memory.resolution_m();
  memory.update({}, Pose2D{}, 0.0);  // the window around the robot at the origin
  for (int k = 0; k < 30; ++k) {
    memory.set_log_odds(at(1.0 + (k + 0.5) * res, 2.0 + 0.5 * res), 3.0);  // 30 cells in a row
  }
  std::array<MapCell, 64> all{};
  ASSERT_EQ(memory.occupied_cells(all), 30U);
  ASSERT_EQ(memory.occupied_count(), 30U);
  for (std::size_t k = 0; k < 30; ++k) {
    EXPECT_TRUE(memory.occupied(at(all[k].x_m, all[k].y_m))) << k;
    EXPECT_NEAR(all[k].y_m, 2.0 + 0.5 * res, 0.5 * res) << k;
  }
  std::array<MapCell, 10> few{};
  ASSERT_EQ(memory.occupied_cells(few), 10U);  // every third
  for (std::size_t k = 1; k < 10; ++k) {
    EXPECT_NEAR(few[k].x_m - few[k - 1].x_m, 3 * res, 1e-4) << k;
  }
  std::array<MapCell, 7> seven{};
  EXPECT_EQ(memory.occupied_cells(seven), 6U) << "every fifth of 30: never more than fit";
  memory.reset(params());
  EXPECT_EQ(memory.occupied_cells(all), 0U);
}

// A wall at x = 2 from y = -3 to 3 with a gap of 1.0 m around y = 0.8.
void wall_with_gap(ObstacleMemory& m, double gap_centre_y) {
  for (double y = -3.0; y <= 3.0; y += 0.05) {
    if (std::abs(y - gap_centre_y) < 0.5) continue;
    m.set_log_odds(m.cell_of(2.0, y), 2.0);
  }
}

TEST_F(Memory, TheSearchFindsTheGapInAWall) {
  memory.update({}, Pose2D{}, 0.1);  // place the window at the origin
  wall_with_gap(memory, 0.8);
  SubgoalSearch search;
  search.begin(memory, params(), 0.309, {0.0, 0.0}, {3.5, 0.0}, 0.3);
  SubgoalSearch::Result r = SubgoalSearch::Result::kRunning;
  for (int i = 0; i < 100 && r == SubgoalSearch::Result::kRunning; ++i) r = search.run(500);
  ASSERT_EQ(r, SubgoalSearch::Result::kFound);
  bool through_gap = false;
  for (const geometry::Vec2& p : search.path()) {
    EXPECT_FALSE(search.lethal_at(p));
    if (std::abs(p.x() - 2.0) < 0.06) through_gap = std::abs(p.y() - 0.8) < 0.2;
  }
  EXPECT_TRUE(through_gap) << "the way crosses the wall in the middle of the gap";
  EXPECT_LE((search.path().back() - geometry::Vec2{3.5, 0.0}).norm(), 0.3 + 0.1);
}

TEST_F(Memory, ABoxHasNoWay) {
  memory.update({}, Pose2D{}, 0.1);
  for (double a = 0.0; a < 2.0 * kPi; a += 0.01) {
    memory.set_log_odds(memory.cell_of(1.5 * std::cos(a), 1.5 * std::sin(a)), 2.0);
  }
  SubgoalSearch search;
  search.begin(memory, params(), 0.309, {0.0, 0.0}, {3.5, 0.0}, 0.3);
  SubgoalSearch::Result r = SubgoalSearch::Result::kRunning;
  for (int i = 0; i < 100 && r == SubgoalSearch::Result::kRunning; ++i) r = search.run(500);
  EXPECT_EQ(r, SubgoalSearch::Result::kNoPath);
}

// The planner in mode navigator, with lidar-like beams, against a world of segments.
struct Segment {
  geometry::Vec2 a;
  geometry::Vec2 b;
};

double cast(const std::vector<Segment>& world, const geometry::Vec2& o, double angle,
            double max_range) {
  const geometry::Vec2 d = geometry::unit_vector(angle);
  double best = max_range;
  for (const Segment& s : world) {
    const geometry::Vec2 e = s.b - s.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const geometry::Vec2 w = s.a - o;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

std::vector<RangeReading> scan_at(const std::vector<Segment>& world, const Pose2D& pose) {
  std::vector<RangeReading> scan;
  for (int i = 0; i < 72; ++i) {
    const double bearing = std::remainder(2.0 * kPi * i / 72.0, 2.0 * kPi);
    scan.push_back(beam(bearing, cast(world, {pose.x_m, pose.y_m}, pose.theta_rad + bearing, 5.0)));
  }
  return scan;
}

class NavigatorStep : public ::testing::Test {
 protected:
  NavigatorStep()
      : config(shipped_config(PlannerKind::kFuzzy, TrapMode::kNavigator)),
        planner(make_planner(config)),
        state(testing::local_state(*planner)),
        navigation(state->navigation.get()) {}
  PlannerConfig config;
  std::unique_ptr<Planner> planner;
  std::unique_ptr<LocalState> state;  // mode navigator: it owns the NavigationState
  NavigationState* navigation;
};

TEST_F(NavigatorStep, TheSubgoalLiesInTheGapAcrossTheWay) {
  // A wall across the straight way to the goal with a gap off to the left.
  const std::vector<Segment> world{{{2.0, -3.0}, {2.0, 0.5}}, {{2.0, 1.5}, {2.0, 4.0}}};
  const Pose2D pose;
  const std::vector<RangeReading> scan = scan_at(world, pose);
  PlannerInput in = make_input(kNoReadings, 4.0, 0.0, config);
  in.readings = scan;
  in.pose = pose;
  PlannerOutput out;
  for (int i = 0; i < 10; ++i) out = planner->step(in, *state, i * kStepNs);
  ASSERT_EQ(out.status, PlannerStatus::kOk);
  ASSERT_TRUE(out.diag.has_subgoal);
  // The subgoal leads to the gap (y in [0.5, 1.5] at the wall), not straight into the wall.
  const double bearing = std::atan2(out.diag.subgoal_y_m, out.diag.subgoal_x_m);
  EXPECT_GT(bearing, 0.1) << out.diag.subgoal_x_m << ", " << out.diag.subgoal_y_m;
  EXPECT_GT(out.command.angular_radps, 0.0) << "turns left, towards the gap";
}

TEST_F(NavigatorStep, AClosedBoxGivesNoPathAndThenAStop) {
  std::vector<Segment> box;
  for (int k = 0; k < 4; ++k) {
    const double a0 = k * kPi / 2.0;
    box.push_back({{1.2 * std::cos(a0) + 1.2 * std::cos(a0 + kPi / 2.0),
                    1.2 * std::sin(a0) + 1.2 * std::sin(a0 + kPi / 2.0)},
                   {1.2 * std::cos(a0) - 1.2 * std::cos(a0 + kPi / 2.0),
                    1.2 * std::sin(a0) - 1.2 * std::sin(a0 + kPi / 2.0)}});
  }
  const std::vector<RangeReading> scan = scan_at(box, Pose2D{});
  PlannerInput in = make_input(kNoReadings, 4.0, 0.0, config);
  in.readings = scan;
  PlannerOutput out;
  int no_path = 0;
  for (int i = 0; i < 400; ++i) {
    out = planner->step(in, *state, i * kStepNs);
    no_path += out.status == PlannerStatus::kNoPath ? 1 : 0;
  }
  EXPECT_GT(no_path, 300);
  EXPECT_EQ(out.status, PlannerStatus::kNoPath);
  EXPECT_EQ(out.command.linear_mps, 0.0) << "looked around once, then stands still";
  EXPECT_EQ(out.command.angular_radps, 0.0);
}

TEST_F(NavigatorStep, ANewGoalStartsAfresh) {
  const std::vector<Segment> world{{{2.0, -3.0}, {2.0, 3.0}}};
  PlannerInput in = make_input(kNoReadings, 4.0, 0.0, config);
  const std::vector<RangeReading> scan = scan_at(world, Pose2D{});
  in.readings = scan;
  for (int i = 0; i < 5; ++i) (void)planner->step(in, *state, i * kStepNs);
  ASSERT_GT(navigation->memory.occupied_count(), 0U);
  ASSERT_GT(navigation->searches, 0U);
  in.goal.x_m = 4.1;  // within the goal's tolerance: the same goal, re-sent
  const std::uint32_t searches = navigation->searches;
  (void)planner->step(in, *state, 5 * kStepNs);
  EXPECT_GE(navigation->searches, searches) << "memory and way kept";
  EXPECT_GT(navigation->memory.occupied_count(), 0U);
  in.goal.x_m = -4.0;
  (void)planner->step(in, *state, 6 * kStepNs);
  EXPECT_EQ(navigation->searches, 1U) << "a new goal: the way and memory of the old are gone";
}

TEST_F(NavigatorStep, TheStateOwnsItsNavigationStateAndResetForgetsIt) {
  ASSERT_NE(navigation, nullptr);
  PlannerConfig paper = config;
  paper.mode = TrapMode::kPaper;
  EXPECT_EQ(testing::local_state(*make_planner(paper))->navigation.get(), nullptr) << "paper";
  const std::vector<Segment> world{{{2.0, -3.0}, {2.0, 3.0}}};
  PlannerInput in = make_input(kNoReadings, 4.0, 0.0, config);
  const std::vector<RangeReading> scan = scan_at(world, Pose2D{});
  in.readings = scan;
  for (int i = 0; i < 5; ++i) (void)planner->step(in, *state, i * kStepNs);
  ASSERT_GT(navigation->searches, 0U);
  planner->reset(*state);  // another robot: nothing of the first one's memory and way
  EXPECT_EQ(state->navigation.get(), navigation) << "kept, not reallocated";
  EXPECT_EQ(navigation->searches, 0U);
  const auto fresh = testing::local_state(*planner);
  for (int i = 0; i < 5; ++i) {
    const PlannerOutput a = planner->step(in, *state, (100 + i) * kStepNs);
    const PlannerOutput b = planner->step(in, *fresh, (100 + i) * kStepNs);
    EXPECT_EQ(a.command.linear_mps, b.command.linear_mps) << i;
    EXPECT_EQ(a.command.angular_radps, b.command.angular_radps) << i;
    EXPECT_EQ(a.diag.searches, b.diag.searches) << i;
  }
}

TEST_F(NavigatorStep, ABlockedRobotTurnsTowardsTheSubgoalFirstThenAway) {
  // A wall ahead whose end is on the left: the way leads left, round the end, to the goal
  // straight ahead. The governor stops 0.35 m short of a point, so the wall 0.3 m beyond the
  // disc blocks the way ahead.
  config.command.stop_margin_m = 0.35;
  const std::vector<Segment> world{{{0.6, -3.0}, {0.6, 0.5}}};
  const std::vector<RangeReading> scan = scan_at(world, Pose2D{});
  PlannerInput in = make_input(kNoReadings, 4.0, 0.0, config);
  in.readings = scan;
  std::int64_t t = 0;
  const auto step = [&](const Planner& p, LocalState& s) {
    const PlannerOutput out = p.step(in, s, t);
    t += kStepNs;
    return out;
  };
  const auto remember_the_wall = [&](const Planner& p, LocalState& s) {
    PlannerOutput out;
    for (int i = 0; i < 20; ++i) out = step(p, s);
    return out;
  };
  const std::unique_ptr<Planner> blocked = make_planner(config);
  const auto robot = testing::local_state(*blocked);
  PlannerOutput out = remember_the_wall(*blocked, *robot);
  ASSERT_TRUE(out.diag.has_subgoal);
  ASSERT_GT(std::atan2(out.diag.subgoal_y_m, out.diag.subgoal_x_m),
            config.navigator.blocked_aligned_rad);
  // The robot was turning right (away from the way) when the block began.
  robot->last_command.angular_radps = -1.0;
  robot->blocked_since_ns = -1;
  out = step(*blocked, *robot);
  EXPECT_EQ(out.command.linear_mps, 0.0) << "blocked";
  EXPECT_GT(out.command.steering, 0.0) << "towards the subgoal, against the turn it was in";
  // Still blocked after blocked_turn_to_way_s: it turns on the way it turns (away).
  robot->last_command.angular_radps = -1.0;
  robot->blocked_since_ns =
      t - static_cast<std::int64_t>((config.navigator.blocked_turn_to_way_s + 0.1) * 1e9);
  out = step(*blocked, *robot);
  EXPECT_EQ(out.command.linear_mps, 0.0);
  EXPECT_LT(out.command.steering, 0.0);

  // Facing the subgoal already (within blocked_aligned_rad): the turn it is in goes on.
  config.navigator.blocked_aligned_rad = 3.0;
  const std::unique_ptr<Planner> aligned = make_planner(config);
  const auto facing = testing::local_state(*aligned);
  ASSERT_TRUE(remember_the_wall(*aligned, *facing).diag.has_subgoal);
  facing->last_command.angular_radps = -1.0;
  facing->blocked_since_ns = -1;
  out = step(*aligned, *facing);
  EXPECT_EQ(out.command.linear_mps, 0.0);
  EXPECT_LT(out.command.steering, 0.0);
}

TEST_F(NavigatorStep, ZeroAllocationsOver10000Steps) {
  // A robot driving along a corridor with posts: memory updates, rolling, searches spanning
  // steps, subgoals, invalid scans in between.
  std::vector<Segment> world{{{-5.0, -1.2}, {60.0, -1.2}}, {{-5.0, 1.2}, {60.0, 1.2}}};
  for (double x = 2.0; x < 60.0; x += 3.0) world.push_back({{x, -0.3}, {x + 0.2, 0.3}});
  auto invalid = empty_ring(16);
  for (RangeReading& r : invalid) r.valid = false;
  PlannerInput in = make_input(kNoReadings, 55.0, 0.0, config);
  PlannerInput bad = make_input(invalid, 55.0, 0.0, config);
  std::vector<RangeReading> scan = scan_at(world, Pose2D{});
  in.readings = scan;
  (void)planner->step(in, *state, 0);  // warm-up outside the scope

  std::uint32_t searches_before = navigation->searches;
  const fuzzynav::testing::AllocationScope scope;
  for (int i = 1; i <= 10000; ++i) {
    // The robot moves 5 cm per step along x, wrapping back, so the window rolls.
    Pose2D pose;
    pose.x_m = 0.05 * (i % 1000);
    pose.y_m = 0.2 * std::sin(0.01 * i);
    std::vector<RangeReading>& s = scan;  // reused storage: no allocation
    for (int k = 0; k < 72; ++k) {
      s[static_cast<std::size_t>(k)].range_m =
          cast(world, {pose.x_m, pose.y_m}, s[static_cast<std::size_t>(k)].bearing_rad, 5.0);
    }
    in.pose = pose;
    bad.pose = pose;
    (void)planner->step(i % 97 == 0 ? bad : in, *state, i * kStepNs);
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_GT(navigation->searches, searches_before + 100) << "searches ran during the steps";
}

}  // namespace
}  // namespace fuzzynav::core
