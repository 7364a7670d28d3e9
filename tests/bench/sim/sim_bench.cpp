// fuzzynav-bench-sim: cost of the simulator's hot queries on a BARN world (median world,
// 260 posts): a sonar-ring sweep, a 72-beam sweep and the clearance query of every physics
// step. Together they bound how many simulated seconds a core runs per wall-clock second.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <numbers>
#include <string>

#include "sim_client/sensor/range_sensor.hpp"
#include "sim_client/world/obstacle_map.hpp"

namespace {

using namespace fuzzynav;

std::string barn_world() {
  const char* env = std::getenv("FUZZYNAV_BARN_DIR");  // NOLINT(concurrency-mt-unsafe): main thread
  return std::string(env != nullptr ? env : "/work/shared/data/barn") + "/world_010.txt";
}

// Poses along the corridor and through the obstacle field.
core::Pose2D pose_at(int i) {
  return {-2.25 + 0.8 * std::sin(0.37 * i), 3.0 + 0.05 * (i % 160), 0.1 * i};
}

void sweep(benchmark::State& state, const sim::SensorLayout& layout) {
  const sim::World world = sim::load_world(barn_world());
  const sim::ObstacleMap map(world);
  sim::RangeSensor sensor(layout, 1);
  std::array<core::RangeReading, core::kMaxReadings> out{};
  const std::span<core::RangeReading> readings(out.data(), layout.sensors.size());
  int i = 0;
  for (auto _ : state) {
    sensor.sense(map, pose_at(i++), readings);
    benchmark::DoNotOptimize(out[0].range_m);
  }
  state.counters["readings"] = static_cast<double>(layout.sensors.size());
}

void bm_sonar_ring_sweep(benchmark::State& state) {
  sim::SensorLayout ring = sim::make_beam_ring("ring16", 16, 2.0 * std::numbers::pi);
  ring.cone_width_rad = 0.4363;
  ring.noise = {0.02, 0.01, 0.01};
  sweep(state, ring);
}
BENCHMARK(bm_sonar_ring_sweep);

void bm_beam_sweep(benchmark::State& state) {
  sweep(state, sim::make_beam_ring("lidar", static_cast<std::size_t>(state.range(0)),
                                   2.0 * std::numbers::pi));
}
BENCHMARK(bm_beam_sweep)->Arg(72)->Arg(256);

void bm_clearance_query(benchmark::State& state) {
  const sim::World world = sim::load_world(barn_world());
  const sim::ObstacleMap map(world);
  int i = 0;
  for (auto _ : state) {
    const core::Pose2D p = pose_at(i++);
    benchmark::DoNotOptimize(map.distance({p.x_m, p.y_m}, 2.309));
  }
}
BENCHMARK(bm_clearance_query);

}  // namespace

BENCHMARK_MAIN();
