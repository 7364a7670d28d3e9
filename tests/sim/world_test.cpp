#include "sim_client/world/world.hpp"

#include <gtest/gtest.h>

#include <string>

#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

using testing::barn_dir;
TEST(WorldFile, BarnWorldLoadsWithDeclaredCounts) {
  const World w = load_world(barn_dir() + "/world_001.txt");
  EXPECT_EQ(w.name, "world_001");
  EXPECT_EQ(w.circles.size(), 237U);
  EXPECT_TRUE(w.segments.empty());
  EXPECT_DOUBLE_EQ(w.start.x_m, -2.25);
  EXPECT_DOUBLE_EQ(w.start.y_m, 3.0);
  EXPECT_DOUBLE_EQ(w.start.theta_rad, 1.57);
  EXPECT_DOUBLE_EQ(w.goal_m.y(), 13.0);
  EXPECT_DOUBLE_EQ(w.goal_tolerance_m, 1.0);
  EXPECT_DOUBLE_EQ(w.timeout_s, 100.0);
  ASSERT_TRUE(w.robot_radius_m.has_value());
  EXPECT_DOUBLE_EQ(*w.robot_radius_m, 0.309);
  EXPECT_DOUBLE_EQ(w.path_length_m, 12.4312);
  EXPECT_DOUBLE_EQ(w.optimal_time_s, 6.2156);
  EXPECT_FALSE(w.waypoints_m.empty());
  for (const Circle& c : w.circles) {
    EXPECT_DOUBLE_EQ(c.radius_m, 0.075);
  }
}

TEST(WorldFile, SegmentsPolygonsAndUnknownKeywords) {
  const World w = parse_world(
      "# demo\nstart 0 0 0\ngoal 5 0\nsegment 1 -1 1 1\npolygon 2 2 3 2 3 3\n"
      "frobnicate 1 2 3\ncircle 4 4 0.5\nobstacle_count 3\n",
      "demo.txt");
  EXPECT_EQ(w.segments.size(), 1U);
  ASSERT_EQ(w.polygons.size(), 1U);
  EXPECT_EQ(w.polygons[0].vertices_m.size(), 3U);
  EXPECT_EQ(w.circles.size(), 1U);
  EXPECT_FALSE(w.robot_radius_m.has_value());
  EXPECT_DOUBLE_EQ(w.path_length_m, 5.0);  // straight line when no reference path is given
  EXPECT_DOUBLE_EQ(w.optimal_time_s, 2.5);
}

struct BadWorld {
  const char* text;
  const char* expected;  // start of the message
};

class WorldErrors : public ::testing::TestWithParam<BadWorld> {};

TEST_P(WorldErrors, ReportFileAndLine) {
  try {
    (void)parse_world(GetParam().text, "bad.txt");
    FAIL() << "no error for: " << GetParam().text;
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(GetParam().expected, 0), 0U) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, WorldErrors,
    ::testing::Values(
        BadWorld{"start 0 0 0\ngoal 1 1\ncircle 1 2\n", "bad.txt:3: circle expects 3"},
        BadWorld{"start 0 0 0\ngoal 1 x\n", "bad.txt:2: goal: 'x' is not"},
        BadWorld{"start 0 0 0\ngoal 1 1\ncircle 1 1 -2\n", "bad.txt:3: circle must be > 0"},
        BadWorld{"start 0 0 nan\ngoal 1 1\n", "bad.txt:1: start: 'nan'"},
        BadWorld{"start 0 0 0\n", "bad.txt:1: missing 'goal"},
        BadWorld{"goal 1 1\n# c\n", "bad.txt:2: missing 'start"},
        BadWorld{"start 0 0 0\ngoal 1 1\nobstacle_count 2\ncircle 1 1 1\n",
                 "bad.txt:3: obstacle_count says 2"},
        BadWorld{"start 0 0 0\ngoal 1 1\npolygon 0 0 1 1\n", "bad.txt:3: polygon expects"},
        BadWorld{"start 0 0 0\ngoal 1 1\nsegment 1 1 1 1\n", "bad.txt:3: segment has zero"},
        BadWorld{"start 0 0 0\ngoal 1 1\nbounds 0 0 -1 5\n", "bad.txt:3: bounds must"}));

TEST(WorldFile, MissingFileNamesThePath) {
  EXPECT_THROW((void)load_world("/nonexistent/w.txt"), WorldError);
}

}  // namespace
}  // namespace fuzzynav::sim
