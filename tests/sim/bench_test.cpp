// The bench: results do not depend on the number of threads, and every episode is there.
#include "sim_client/app/bench.hpp"

#include <gtest/gtest.h>

#include "core/planner/planner_factory.hpp"
#include "tests/sim/test_paths.hpp"

namespace fuzzynav::sim {
namespace {

BenchPlan small_plan(int jobs) {
  const SimConfig cfg = load_sim_config(testing::config_dir() + "/sim.yaml");
  BenchPlan plan;
  plan.worlds = load_worlds({testing::config_dir() + "/worlds/open_field.txt",
                             testing::config_dir() + "/worlds/corridor_bend.txt"});
  plan.planners = {parse_planner_choice("apf"), parse_planner_choice("vfh")};
  plan.sensors = {sensor_layout(cfg, "ring16"), sensor_layout(cfg, "lidar36")};
  plan.planner_base = core::load_planner_config(cfg.planner_config_path);
  plan.episode = cfg.episode;
  plan.runs = 2;
  plan.jobs = jobs;
  return plan;
}

TEST(Bench, SameResultsWhateverTheThreadCount) {
  std::size_t sunk = 0;
  const BenchResult one =
      run_bench(small_plan(1),
                [&](const World&, const EpisodeResult& r) { sunk += r.path.empty() ? 0 : 1; }, {});
  const BenchResult three = run_bench(small_plan(3), {}, {});
  ASSERT_EQ(one.episodes.size(), 2U * 2U * 2U * 2U);
  EXPECT_EQ(sunk, one.episodes.size());  // the sink saw every path
  ASSERT_EQ(three.episodes.size(), one.episodes.size());
  for (std::size_t i = 0; i < one.episodes.size(); ++i) {
    const EpisodeResult& a = one.episodes[i];
    const EpisodeResult& b = three.episodes[i];
    EXPECT_EQ(a.world, b.world);
    EXPECT_EQ(a.planner, b.planner);
    EXPECT_EQ(a.sensor, b.sensor);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_EQ(a.sim_time_s, b.sim_time_s);
    EXPECT_EQ(a.path_length_m, b.path_length_m);
    EXPECT_TRUE(b.path.empty());  // dropped after the sink
  }
  // Runs of one configuration get their own seeds.
  EXPECT_NE(one.episodes[0].seed, one.episodes[1].seed);
  EXPECT_GT(one.sim_time_s, 0.0);
}

TEST(Bench, LoadsEveryWorldOfAFolderInNameOrder) {
  const auto worlds = load_worlds({testing::config_dir() + "/worlds"});
  ASSERT_EQ(worlds.size(), 4U);
  EXPECT_EQ(worlds[0].name, "cluttered_room");
  EXPECT_EQ(worlds[3].name, "u_trap");
  EXPECT_THROW((void)load_worlds({testing::config_dir() + "/rules"}), WorldError);
}

}  // namespace
}  // namespace fuzzynav::sim
