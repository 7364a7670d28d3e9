// Moving obstacles in episodes (issue 22): who caused a collision with a mover, and a
// closed-loop episode on a shipped moving-obstacle world, deterministic per seed.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "sim_client/episode/episode.hpp"
#include "sim_client/report/episode_report.hpp"
#include "sim_client/report/svg.hpp"
#include "tests/sim/episode_runner.hpp"
#include "tests/sim/goal_steering_planner.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

EpisodeResult run(const World& world, const core::Planner& planner, std::uint64_t seed = 1) {
  return testing::run_in_process(world, planner, seed);
}

TEST(MoverCollision, AMoverDrivingIntoAStoppedRobotIsTheObstaclesFault) {
  const World world = parse_world(
      "start 0 0 0\ngoal 10 0\nrobot_radius 0.3\n"
      "mover bus disc 0.5 pingpong speed 1 points 5 0 -5 0\n",
      "bus.txt");
  const testing::StopPlanner planner;
  const EpisodeResult r = run(world, planner);
  ASSERT_EQ(r.outcome, Outcome::kCollision);
  EXPECT_EQ(r.collision_cause, CollisionCause::kObstacle);
  EXPECT_EQ(r.collision_mover, "bus");
  EXPECT_NEAR(r.sim_time_s, 4.2, 0.011);  // the bus's front (x = 0.8 - 0.5) meets the disc
  EXPECT_NEAR(r.collision_point_m->x(), 0.0, 1e-12);
  EXPECT_LE(r.min_mover_clearance_m, 0.0);
  EXPECT_NE(summary_line(r).find("hit by mover bus"), std::string::npos) << summary_line(r);
  const std::vector<EpisodeResult> eps{r};
  const auto s = summarize(eps);
  EXPECT_DOUBLE_EQ(s[0].collision_rate, 1.0);
  EXPECT_DOUBLE_EQ(s[0].hit_by_mover_rate, 1.0);
}

TEST(MoverCollision, DrivingIntoAMoverIsTheRobotsFault) {
  // A mover that creeps (1 mm/s) across the robot's straight line to the goal.
  const World world = parse_world(
      "start 0 0 0\ngoal 10 0\nrobot_radius 0.3\n"
      "mover post disc 0.5 pingpong speed 0.001 points 4 0 4 0.1\n",
      "post.txt");
  const testing::GoalSteeringPlanner planner;
  const EpisodeResult r = run(world, planner);
  ASSERT_EQ(r.outcome, Outcome::kCollision);
  EXPECT_EQ(r.collision_cause, CollisionCause::kRobot);
  EXPECT_EQ(r.collision_mover, "post");
  EXPECT_NEAR(r.collision_point_m->x(), 3.2, 0.02);
  const std::vector<EpisodeResult> eps{r};
  EXPECT_DOUBLE_EQ(summarize(eps)[0].hit_by_mover_rate, 0.0);
  // A static wall: the robot's fault, no mover named.
  const World wall =
      parse_world("start 0 0 0\ngoal 6 0\nrobot_radius 0.25\nsegment 3 -2 3 2\n", "wall.txt");
  const EpisodeResult w = run(wall, planner);
  ASSERT_EQ(w.outcome, Outcome::kCollision);
  EXPECT_EQ(w.collision_cause, CollisionCause::kRobot);
  EXPECT_TRUE(w.collision_mover.empty());
  EXPECT_TRUE(std::isnan(w.min_mover_clearance_m));
}

TEST(MoverCollision, NoCollisionNoCause) {
  const World world = load_world(testing::config_dir() + "/worlds/open_field.txt");
  const testing::GoalSteeringPlanner planner;
  const EpisodeResult r = run(world, planner);
  EXPECT_EQ(r.outcome, Outcome::kReached);
  EXPECT_EQ(r.collision_cause, CollisionCause::kNone);
  std::ostringstream json;
  write_episode_json(json, r, false);
  EXPECT_NE(json.str().find(R"("collision_cause":null,"collision_mover":null)"), std::string::npos)
      << json.str();
}

TEST(MoverEpisode, ClosedLoopOnAShippedDynamicWorldIsDeterministic) {
  const World world = load_world(testing::config_dir() + "/worlds/dynamic/medium_003.txt");
  ASSERT_GE(world.movers.size(), 2U);
  const testing::GoalSteeringPlanner planner;
  const EpisodeResult a = run(world, planner, 7);
  const EpisodeResult b = run(world, planner, 7);
  EXPECT_GT(a.planner_steps, 10U);
  EXPECT_FALSE(std::isnan(a.min_mover_clearance_m));
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.collision_cause, b.collision_cause);
  EXPECT_EQ(a.collision_mover, b.collision_mover);
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.min_mover_clearance_m, b.min_mover_clearance_m);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(a.path[i].x_m, b.path[i].x_m);
    EXPECT_EQ(a.path[i].danger, b.path[i].danger);
    EXPECT_EQ(a.path[i].clearance_m, b.path[i].clearance_m);
  }
  std::ostringstream ja;
  std::ostringstream jb;
  write_csv_row(ja, a);
  write_csv_row(jb, b);
  // Every column but wall_time_s (the 18th) matches.
  const auto strip_wall = [](const std::string& row) {
    std::string out;
    int col = 0;
    for (const char c : row) {
      col += c == ',' ? 1 : 0;
      if (col != 17 || c == ',') {
        out += c;
      }
    }
    return out;
  };
  EXPECT_EQ(strip_wall(ja.str()), strip_wall(jb.str()));
}

TEST(MoverReport, PicturesShowMoversAndWhoCollided) {
  const World world = parse_world(
      "start 0 0 0\ngoal 10 0\nbounds -1 -1 11 4\n"
      "mover tram disc 0.5 pingpong speed 1 points 0 3 10 3\n",
      "tram.txt");
  EpisodeResult r;
  r.world = "tram";
  r.robot_radius_m = 0.3;
  r.path = {{0, 0, 0, 0, 0.5, 0, 0.1, 1}, {1, 1, 0, 0, 0.5, 0, 0.1, 1}};
  const auto svg_at = [&](double end_s) {
    r.sim_time_s = end_s;
    std::ostringstream s;
    write_episode_svg(s, world, r, PathColour::kSpeed, 1.0);
    return s.str();
  };
  const std::string at2 = svg_at(2.0);
  EXPECT_NE(at2.find("<g class=\"movers\">"), std::string::npos);
  EXPECT_NE(at2.find(">tram</text>"), std::string::npos);
  EXPECT_NE(at2, svg_at(4.0));  // drawn where it is at the end
  std::ostringstream plain;
  write_episode_svg(plain, parse_world("start 0 0 0\ngoal 5 0\n", "p.txt"), r, PathColour::kSpeed,
                    1.0);
  EXPECT_EQ(plain.str().find("class=\"movers\""), std::string::npos);

  // The overview splits collisions into the robot's and the movers'.
  ConfigSummary c;
  c.planner = "apf";
  c.sensor = "ring16";
  c.episodes = 4;
  c.success_rate = 0.5;
  c.collision_rate = 0.5;
  c.hit_by_mover_rate = 0.25;
  std::ostringstream overview;
  const std::vector<ConfigSummary> cs{c};
  write_overview_svg(overview, cs);
  EXPECT_NE(overview.str().find("width=\"120.000\" height=\"22.000\" fill=\"#822\""),
            std::string::npos)
      << overview.str();
  EXPECT_NE(overview.str().find("width=\"120.000\" height=\"22.000\" fill=\"#d22\""),
            std::string::npos);
}

}  // namespace
}  // namespace fuzzynav::sim
