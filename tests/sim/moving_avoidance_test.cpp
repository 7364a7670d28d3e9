// Closed loop (issue 22): the shipped planner (fuzzy, mode navigator) with the 72-beam lidar
// avoids a cylinder walking head-on at it and one crossing its course
// (config/worlds/scenarios), on three noise seeds each; with moving obstacles not followed
// (navigator.moving_horizon_s: 0) the same robot drives into them.
#include <gtest/gtest.h>

#include <string>

#include "core/planner/planner_factory.hpp"
#include "sim_client/app/sim_config.hpp"
#include "sim_client/episode/episode.hpp"
#include "sim_client/link/link.hpp"
#include "sim_client/world/obstacle_map.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

EpisodeResult run(const std::string& scenario, std::uint64_t seed, bool follow_movers) {
  const SimConfig cfg = load_sim_config(testing::config_dir() + "/sim.yaml");
  core::PlannerConfig planner_config = core::load_planner_config(cfg.planner_config_path);
  if (!follow_movers) planner_config.navigator.moving_horizon_s = 0.0;
  const auto planner = core::make_planner(planner_config);
  const World world = load_world(testing::config_dir() + "/worlds/scenarios/" + scenario + ".txt");
  const ObstacleMap map(world);
  const SensorLayout layout = sensor_layout(cfg, "lidar72");
  const auto link = make_inproc_link(*planner);
  EpisodeSpec spec;
  spec.world = &world;
  spec.map = &map;
  spec.sensor = &layout;
  spec.limits = planner_config.limits;
  spec.config = cfg.episode;
  spec.planner_label = "fuzzy/navigator";
  spec.seed = seed;
  return run_episode(spec, *link);
}

class MovingAvoidance : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAvoidance, TheNavigatorLetsTheCylinderPassAndReachesTheGoal) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const EpisodeResult r = run(GetParam(), seed, true);
    EXPECT_EQ(r.outcome, Outcome::kReached) << GetParam() << " seed " << seed;
    EXPECT_GT(r.min_mover_clearance_m, 0.0) << GetParam() << " seed " << seed;
  }
}

TEST_P(MovingAvoidance, WithoutFollowingMovingObstaclesTheRobotHitsIt) {
  int collisions = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    collisions += run(GetParam(), seed, false).outcome == Outcome::kCollision ? 1 : 0;
  }
  EXPECT_GT(collisions, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Scenarios, MovingAvoidance, ::testing::Values("head_on", "crossing"));

}  // namespace
}  // namespace fuzzynav::sim
