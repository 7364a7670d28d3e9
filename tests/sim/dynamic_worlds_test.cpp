// The moving-obstacle world generator (issue 22): determinism, validity, layering over BARN,
// and the shipped worlds of config/worlds/dynamic being exactly what their command makes.
#include "sim_client/world/dynamic_worlds.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim_client/world/geometry.hpp"
#include "sim_client/world/obstacle_map.hpp"
#include "sim_client/world/world.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

GeneratorRun run_of(Difficulty d, std::uint64_t seed) {
  GeneratorRun r;
  r.difficulty = d;
  r.seed = seed;
  r.command = "test";
  return r;
}

TEST(DynamicWorlds, SameSeedSameTextOtherSeedOtherText) {
  const GeneratorRun a = run_of(Difficulty::kMedium, 5);
  EXPECT_EQ(make_dynamic_world(a, 3), make_dynamic_world(a, 3));
  EXPECT_NE(make_dynamic_world(a, 3), make_dynamic_world(run_of(Difficulty::kMedium, 6), 3));
  EXPECT_NE(make_dynamic_world(a, 3), make_dynamic_world(a, 4));
  EXPECT_NE(make_dynamic_world(a, 3), make_dynamic_world(run_of(Difficulty::kHard, 5), 3));
}

// Every mover at every time of the episode keeps clear of the start and the goal, and crosses
// the start-goal line; at t = 0 none overlaps another or a static obstacle.
void expect_valid(const World& w, Difficulty d, const ObstacleMap* statics) {
  const Eigen::Vector2d start(w.start.x_m, w.start.y_m);
  ASSERT_GE(w.movers.size(), static_cast<std::size_t>(kMinMovers)) << w.name;
  ASSERT_LE(w.movers.size(), static_cast<std::size_t>(kMaxMovers)) << w.name;
  const SpeedBand band = speed_band(d);
  for (std::size_t i = 0; i < w.movers.size(); ++i) {
    const Mover& m = w.movers[i];
    EXPECT_EQ(m.shape, MoverShape::kDisc);
    EXPECT_DOUBLE_EQ(m.radius_m, kMoverRadiusM);
    EXPECT_EQ(m.trajectory.mode(), TrajectoryMode::kCurve);
    ASSERT_EQ(m.trajectory.speeds_mps().size(), 1U);
    EXPECT_GE(m.trajectory.speeds_mps()[0], band.min_mps) << w.name;
    EXPECT_LE(m.trajectory.speeds_mps()[0], band.max_mps) << w.name;
    double to_line = 1e9;
    for (double t = 0.0; t <= w.timeout_s; t += 0.05) {
      const Eigen::Vector2d c = m.center_at(t);
      ASSERT_GE((c - start).norm() - m.radius_m, kClearOfEndsM - 1e-9) << w.name << " t " << t;
      ASSERT_GE((c - w.goal_m).norm() - m.radius_m, kClearOfEndsM - 1e-9) << w.name;
      to_line = std::min(to_line, geometry::distance_to_segment(c, start, w.goal_m));
    }
    EXPECT_LT(to_line, 0.1) << w.name << " " << m.name << " does not cross the course";
    const Eigen::Vector2d c0 = m.center_at(0.0);
    if (statics != nullptr) {
      EXPECT_GT(statics->distance(c0, 2.0), m.radius_m) << w.name << " " << m.name;
    }
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GT((c0 - w.movers[j].center_at(0.0)).norm(), 2.0 * kMoverRadiusM) << w.name;
    }
  }
}

TEST(DynamicWorlds, WorldsAreValidDynaBarnCourses) {
  for (const Difficulty d : {Difficulty::kEasy, Difficulty::kMedium, Difficulty::kHard}) {
    for (std::size_t i = 0; i < 10; ++i) {
      const World w = parse_world(make_dynamic_world(run_of(d, 77), i), "gen.txt");
      EXPECT_NEAR((w.goal_m - Eigen::Vector2d(w.start.x_m, w.start.y_m)).norm(), 20.0, 1e-12);
      EXPECT_DOUBLE_EQ(w.timeout_s, 100.0);
      EXPECT_TRUE(w.circles.empty());
      ASSERT_TRUE(w.bounds.has_value());
      expect_valid(w, d, nullptr);
    }
  }
}

TEST(DynamicWorlds, OverBarnKeepsTheStaticWorld) {
  const std::string path = testing::barn_dir() + "/world_050.txt";
  const std::string base_text = read(path);
  const World base = parse_world(base_text, path);
  const GeneratorRun r = run_of(Difficulty::kHard, 3);
  const std::string text = make_dynamic_over(r, 49, base_text, path);
  EXPECT_EQ(text, make_dynamic_over(r, 49, base_text, path));
  EXPECT_NE(text.find(base_text), std::string::npos);  // the BARN file, verbatim
  const World w = parse_world(text, path);
  EXPECT_EQ(w.circles.size(), base.circles.size());
  EXPECT_EQ(w.start.x_m, base.start.x_m);
  EXPECT_EQ(w.goal_m, base.goal_m);
  EXPECT_EQ(w.robot_radius_m, base.robot_radius_m);
  const ObstacleMap statics(base);
  expect_valid(w, Difficulty::kHard, &statics);
}

TEST(DynamicWorlds, NamesAndBands) {
  EXPECT_EQ(parse_difficulty("medium"), Difficulty::kMedium);
  EXPECT_FALSE(parse_difficulty("insane").has_value());
  EXPECT_DOUBLE_EQ(speed_band(Difficulty::kEasy).min_mps, 0.2);
  EXPECT_DOUBLE_EQ(speed_band(Difficulty::kHard).max_mps, 1.5);
}

// The 60 shipped worlds are what `fuzzynav-sim worlds dynamic` writes for the command in
// their header: regenerating them gives the same bytes.
TEST(DynamicWorlds, ShippedWorldsAreReproducible) {
  const std::string dir = testing::config_dir() + "/worlds/dynamic";
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".txt") {
      names.insert(e.path().filename().string());
    }
  }
  EXPECT_EQ(names.size(), 60U);
  for (const Difficulty d : {Difficulty::kEasy, Difficulty::kMedium, Difficulty::kHard}) {
    GeneratorRun r;
    r.difficulty = d;
    r.seed = 1;
    r.command = "fuzzynav-sim worlds dynamic --difficulty " + std::string(to_string(d)) +
                " --count 20 --seed 1 --out config/worlds/dynamic";
    for (std::size_t i = 0; i < 20; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%s_%03zu.txt", std::string(to_string(d)).c_str(), i);
      ASSERT_TRUE(names.count(name) == 1) << name;
      const std::string text = read(dir + "/" + name);
      EXPECT_EQ(text, make_dynamic_world(r, i)) << name;
      expect_valid(parse_world(text, name), d, nullptr);
    }
  }
}

}  // namespace
}  // namespace fuzzynav::sim
