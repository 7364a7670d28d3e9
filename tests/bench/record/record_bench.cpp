// fuzzynav-bench-record (issue 20): what recording costs, side by side in one run.
//  - BM_LoopCycle/record:{0,1}/debug:0: one control cycle of fuzzynavd's ControlLoop over 8
//    robots (the shipped fuzzy planner, mode navigator, 16-sonar scans of a robot driving
//    through BARN world 1, fresh every cycle), without and with every robot recorded: the
//    difference is the control thread's cost of recording (the "recording_us_per_cycle" line
//    after the table). A cycle's time varies by more than recording adds: run with
//    --benchmark_repetitions=15 --benchmark_enable_random_interleaving=true and the line
//    compares the medians.
//  - BM_LoopCycle/record:0/debug:1: the same cycle with a planner_debug sample for every robot
//    every cycle (issue 21; shipped: 5 Hz per robot, at most 4 a cycle): against debug:0 the
//    control thread's cost of one debug sample (readings, verdicts, the obstacle memory's
//    occupied cells, the 17.7 kB hand-off to the outbox), the "debug_us_per_sample" line.
//  - BM_PushCycle/readings:{16,180}: the control thread's part alone: one frame into the ring,
//    drained by a consumer thread.
//  - BM_Writer/zstd:{1,0}: the writer thread's throughput (10 robots' frames) (frames turned into
//    PlannerCycle, cmd_vel and pose messages, chunked, compressed, written), with the bytes on
//    disk per cycle.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>
#include <vector>

#include "core/util/temp_folder.hpp"
#include "server/control/control_loop.hpp"
#include "server/record/byte_ring.hpp"
#include "server/record/cycle_frame.hpp"
#include "server/record/recorded_config.hpp"
#include "server/record/recorder.hpp"
#include "sim_client/sensor/range_sensor.hpp"
#include "sim_client/world/obstacle_map.hpp"
#include "sim_client/world/world.hpp"
#include "tests/server/control_test_support.hpp"
#include "tests/server/service_ports.hpp"

namespace fuzzynav {
namespace {

constexpr std::size_t kRobots = 8;  // ServicePorts' recording writer keeps 8 slots
constexpr std::size_t kSweeps = 200;

// 16-sonar sweeps along BARN world 1's start-goal line (as tests/server/control_alloc_test).
struct Drive {
  Drive() : world(sim::load_world(FUZZYNAV_BARN_DIR "/world_001.txt")) {
    const sim::ObstacleMap map(world);
    sim::SensorLayout ring = sim::make_beam_ring("ring16", 16, 2.0 * M_PI);
    ring.cone_width_rad = 15.0 * M_PI / 180.0;  // sonar cones, as the 16-sonar ring's
    sim::RangeSensor sensor(ring, 3);
    for (std::size_t i = 0; i < kSweeps; ++i) {
      const double f = static_cast<double>(i) / kSweeps;
      poses.push_back({world.start.x_m + f * (world.goal_m.x() - world.start.x_m),
                       world.start.y_m + f * (world.goal_m.y() - world.start.y_m),
                       world.start.theta_rad});
      std::vector<core::RangeReading> r(16);
      sensor.sense(map, poses.back(), r);
      readings.push_back(r);
    }
  }
  sim::World world;
  std::vector<core::Pose2D> poses;
  std::vector<std::vector<core::RangeReading>> readings;
};

const Drive& drive() {
  static const Drive d;
  return d;
}

std::string robot_name(std::size_t i) {
  return "bench" + std::to_string(i);
}

void feed(server::testing::ServicePorts& ports, std::size_t cycle, std::int64_t receive_ns) {
  const Drive& d = drive();
  const std::size_t k = cycle % kSweeps;
  for (std::size_t i = 0; i < kRobots; ++i) {
    const std::string id = robot_name(i);
    server::transport::SonarSample s = server::testing::sonar_ring(id.c_str(), cycle + 1, 1.0);
    s.reading_count = 16;
    s.received_count = 16;
    std::copy(d.readings[k].begin(), d.readings[k].end(), s.readings.begin());
    ports.send(s, receive_ns);
    server::transport::PoseSample p =
        server::testing::pose_sample(id.c_str(), cycle + 1, d.poses[k].x_m, d.poses[k].y_m);
    p.pose.theta_rad = d.poses[k].theta_rad;
    ports.send(p, receive_ns);
  }
}

void BM_LoopCycle(benchmark::State& state) {
  const bool recording = state.range(0) != 0;
  const bool debug = state.range(1) != 0;
  server::config::LoadedConfig loaded = server::testing::shipped_config(core::PlannerKind::kFuzzy);
  loaded.config.loop.debug_period_ns = debug ? 1 : 0;  // every robot every cycle, or never
  loaded.config.loop.debug_per_cycle = static_cast<std::uint32_t>(kRobots);
  const util::TempFolder dir("fuzzynav-bench-record");
  std::unique_ptr<record::Recorder> recorder;
  if (recording) {
    record::RecorderOptions o;
    o.directory = dir.path();
    o.queue_bytes = std::size_t{64} << 20;
    recorder = std::make_unique<record::Recorder>(
        o, record::planner_config_metadata(loaded.config.planner));
  }
  server::testing::ServicePorts ports(kRobots);
  server::control::ControlLoop loop(loaded, ports.inbox, ports.outbox);
  loop.set_recorder(recorder.get());
  const Drive& d = drive();
  for (std::size_t i = 0; i < kRobots; ++i) {
    ports.send(
        server::testing::goal_sample(robot_name(i).c_str(), d.world.goal_m.x(), d.world.goal_m.y()),
        0);
  }
  const std::int64_t period = loaded.config.loop.period_ns;
  std::int64_t now = period;
  std::size_t cycle = 0;
  for (auto _ : state) {
    state.PauseTiming();
    feed(ports, cycle++, now - 1'000'000);
    state.ResumeTiming();
    loop.cycle(now);
    state.PauseTiming();
    ports.drain();
    server::control::LoopEvent e;
    while (loop.events().pop(e)) {
    }
    now += period;
    state.ResumeTiming();
  }
  if (recorder) {
    recorder->stop();
    state.counters["dropped"] = static_cast<double>(loop.stats().records_dropped);
    state.counters["written"] = static_cast<double>(recorder->stats().cycles_written);
  }
  state.counters["robots"] = static_cast<double>(kRobots);
  if (debug) {
    state.counters["debug_samples"] =
        static_cast<double>(ports.writer.debug_total) / static_cast<double>(state.iterations());
  }
}
BENCHMARK(BM_LoopCycle)
    ->ArgNames({"record", "debug"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_PushCycle(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  record::ByteRing ring(std::size_t{16} << 20);
  std::atomic<bool> stop{false};
  std::thread consumer([&] {
    while (!stop.load(std::memory_order_acquire)) {
      if (ring.peek().empty()) {
        std::this_thread::yield();
      } else {
        ring.release();
      }
    }
  });
  record::CycleFrame f;
  f.head.set_robot_id("bench0");
  std::vector<core::RangeReading> readings(n);
  std::uint64_t refused = 0;
  for (auto _ : state) {
    f.head.now_ns += 1;
    refused += record::push_cycle(ring, f, readings) ? 0 : 1;
  }
  stop.store(true, std::memory_order_release);
  consumer.join();
  state.counters["refused"] = static_cast<double>(refused);
  state.counters["frame_bytes"] =
      static_cast<double>(sizeof(record::CycleFrame) + n * sizeof(core::RangeReading));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PushCycle)->ArgName("readings")->Arg(16)->Arg(180);

// Frames of the drive for 10 robots pushed as fast as the ring takes them; the time until the
// writer has written them all.
void BM_Writer(benchmark::State& state) {
  const bool zstd = state.range(0) != 0;
  constexpr std::size_t kFrames = 20'000;
  const Drive& d = drive();
  double bytes = 0;
  for (auto _ : state) {
    const util::TempFolder dir("fuzzynav-bench-writer");
    record::RecorderOptions o;
    o.directory = dir.path();
    o.compression = zstd ? record::McapCompression::zstd : record::McapCompression::none;
    record::Recorder recorder(o, {{"planner.yaml", "kind: fuzzy\n"}});
    record::CycleFrame f;
    f.head.planner_calls = record::kCallStep;
    for (std::size_t i = 0; i < kFrames; ++i) {
      const std::size_t k = (i / 10) % kSweeps;
      f.head.set_robot_id("bench" + std::to_string(i % 10));
      f.head.now_ns = static_cast<std::int64_t>(i / 10) * 10'000'000;
      f.head.pose = d.poses[k];
      f.output.command.linear_mps = 0.4 + 0.001 * static_cast<double>(k);
      f.output.diag.point_count = 16;
      while (!record::push_cycle(recorder.ring(), f, d.readings[k])) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
    }
    recorder.stop();
    bytes = static_cast<double>(recorder.stats().bytes_written);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kFrames));
  state.counters["bytes_per_cycle"] = bytes / kFrames;
}
BENCHMARK(BM_Writer)
    ->ArgName("zstd")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// Prints the control thread's cost of recording: with minus without, per cycle and per robot.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    // The median of the repetitions when there are some (a cycle's time on a shared machine
    // varies by more than recording adds), else the one run.
    for (const Run& r : runs) {
      if (r.run_name.function_name != "BM_LoopCycle") {
        continue;
      }
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        loop_us_[r.run_name.args] = r.GetAdjustedRealTime();
        medians_ = true;
      } else if (r.run_type == Run::RT_Iteration && !medians_) {
        loop_us_[r.run_name.args] = r.GetAdjustedRealTime();
      }
      // Per cycle: from the run, or the median of the repetitions (not their spread).
      if (const auto c = r.counters.find("debug_samples");
          c != r.counters.end() &&
          (r.run_type == Run::RT_Iteration || r.aggregate_name == "median")) {
        debug_samples_ = c->second;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto off = loop_us_.find("record:0/debug:0");
    const auto on = loop_us_.find("record:1/debug:0");
    const auto debug = loop_us_.find("record:0/debug:1");
    if (off != loop_us_.end() && debug != loop_us_.end()) {
      std::printf(
          "debug_us_per_sample %.2f: loop cycle of %zu robots %.1f us with %.2f planner_debug "
          "samples, %.1f us without (ratio %.3f, %s)\n",
          (debug->second - off->second) / std::max(debug_samples_, 1.0), kRobots, debug->second,
          debug_samples_, off->second, debug->second / off->second,
          medians_ ? "medians" : "one run each");
    }
    if (off != loop_us_.end() && on != loop_us_.end()) {
      std::printf(
          "recording_us_per_cycle %.2f (%.2f per robot): loop cycle of %zu robots %.1f us "
          "recorded, %.1f us not (ratio %.3f, %s)\n",
          on->second - off->second, (on->second - off->second) / kRobots, kRobots, on->second,
          off->second, on->second / off->second, medians_ ? "medians" : "one run each");
    }
  }

 private:
  std::map<std::string, double> loop_us_;
  double debug_samples_ = 0.0;
  bool medians_ = false;
};

}  // namespace
}  // namespace fuzzynav

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  fuzzynav::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
