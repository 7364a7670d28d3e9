#pragma once
// `fuzzynav-sim bench`: every world x planner configuration x sensor layout x run, on N
// threads. Worlds and their obstacle grids are loaded once and shared read-only; each thread
// owns its planners, links and sensors, so episodes are independent and the results do not
// depend on the thread count or order.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/planner/planner_config.hpp"
#include "sim_client/app/sim_config.hpp"
#include "sim_client/episode/episode.hpp"
#include "sim_client/world/world.hpp"

namespace fuzzynav::sim {

struct BenchPlan {
  std::vector<World> worlds;
  std::vector<PlannerChoice> planners;
  std::vector<SensorLayout> sensors;
  core::PlannerConfig planner_base;  // kind, mode and radius are set per episode
  EpisodeConfig episode;
  std::uint64_t seed = 1;
  int runs = 1;  // episodes per world and configuration, each with its own seed
  int jobs = 2;
};

// Called on the worker thread right after an episode, e.g. to draw its SVG (which needs the
// path; the bench drops paths afterwards to keep memory flat).
using EpisodeSink = std::function<void(const World&, const EpisodeResult&)>;

struct BenchResult {
  std::vector<EpisodeResult> episodes;  // in plan order: world, planner, sensor, run
  double wall_time_s = 0.0;
  double sim_time_s = 0.0;
};

// Loads DIR (every *.txt in name order) or FILE arguments. Throws WorldError.
std::vector<World> load_worlds(const std::vector<std::string>& paths);

// Seed of one episode: the same for every planner and sensor, so they face the same noise.
std::uint64_t episode_seed(std::uint64_t base, std::size_t world_index, int run);

// Runs the plan; progress(done, total) is called from the calling thread about every 0.2 s.
BenchResult run_bench(const BenchPlan& plan, const EpisodeSink& sink,
                      const std::function<void(std::size_t, std::size_t)>& progress);

}  // namespace fuzzynav::sim
