// Episodes with the goal-steering test planner on hand-made and demo worlds.
#include "sim_client/episode/episode.hpp"

#include <gtest/gtest.h>

#include "tests/sim/episode_runner.hpp"
#include "tests/sim/goal_steering_planner.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

EpisodeResult run(const World& world, std::uint64_t seed) {
  const testing::GoalSteeringPlanner planner;
  return testing::run_in_process(world, planner, seed);
}

TEST(Episode, ReachesTheGoalOnOpenField) {
  const World world = load_world(testing::config_dir() + "/worlds/open_field.txt");
  const EpisodeResult r = run(world, 1);
  EXPECT_EQ(r.outcome, Outcome::kReached);
  EXPECT_LE(r.final_goal_distance_m, world.goal_tolerance_m);
  EXPECT_GT(r.path_length_m, 0.0);
  EXPECT_GT(r.min_clearance_m, 0.0);
  EXPECT_GT(r.barn_metric, 0.0);
  EXPECT_LE(r.barn_metric, 0.5);
  EXPECT_EQ(r.trap_events, 0U);
  EXPECT_GT(r.path.size(), 10U);
  EXPECT_NEAR(r.path_length_m, path_length_m(r.path), 0.05);
}

TEST(Episode, SameSeedSameResult) {
  const World world = load_world(testing::config_dir() + "/worlds/cluttered_room.txt");
  const EpisodeResult a = run(world, 42);
  const EpisodeResult b = run(world, 42);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].x_m, b.path[i].x_m);
    EXPECT_EQ(a.path[i].danger, b.path[i].danger);
  }
  // The noise is seeded: another seed changes what the planner saw.
  const EpisodeResult c = run(world, 43);
  bool differs = false;
  for (std::size_t i = 0; i < std::min(a.path.size(), c.path.size()); ++i) {
    differs = differs || a.path[i].danger != c.path[i].danger;
  }
  EXPECT_TRUE(differs);
}

TEST(Episode, BlindDriveIntoAWallIsACollisionAtTheWall) {
  const World world =
      parse_world("start 0 0 0\ngoal 6 0\nrobot_radius 0.25\nsegment 3 -2 3 2\n", "wall.txt");
  const EpisodeResult r = run(world, 1);
  ASSERT_EQ(r.outcome, Outcome::kCollision);
  ASSERT_TRUE(r.collision_point_m.has_value());
  EXPECT_NEAR(r.collision_point_m->x(), 2.75, 0.02);  // disc touches x = 3
  EXPECT_LE(r.min_clearance_m, 0.0);
  EXPECT_DOUBLE_EQ(r.barn_metric, 0.0);
}

TEST(Episode, NoProgressEndsStuckWithOneTrapEvent) {
  // A planner that always stops makes no progress: one trap event after trap_window_s, and
  // the episode ends as stuck after stuck_time_s, before the timeout.
  const World world = parse_world("start 0 0 0\ngoal 6 0\ntimeout 200\n", "still.txt");
  const ObstacleMap map(world);
  const SensorLayout layout = testing::noisy_ring8();
  const testing::StopPlanner planner;
  const auto link = make_inproc_link(planner);
  EpisodeSpec spec;
  spec.world = &world;
  spec.map = &map;
  spec.sensor = &layout;
  spec.config.stuck_time_s = 20.0;
  const EpisodeResult r = run_episode(spec, *link);
  EXPECT_EQ(r.outcome, Outcome::kStuck);
  EXPECT_NEAR(r.sim_time_s, 20.0, 0.11);
  EXPECT_EQ(r.trap_events, 1U);
  EXPECT_DOUBLE_EQ(r.time_s, 0.0);  // never moved: BARN clock never started
}

}  // namespace
}  // namespace fuzzynav::sim
