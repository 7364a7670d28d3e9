// Per-step time of each planner at 16, 64 and 180 range readings, and a side-by-side table.
// The scans: bench_scan.hpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/planner/fuzzy_planner.hpp"
#include "core/planner/planner_factory.hpp"
#include "tests/bench/planner/bench_scan.hpp"

namespace {

using namespace fuzzynav::core;

const std::string kConfig = std::string(FUZZYNAV_SOURCE_DIR) + "/config/planner.yaml";

// kind, or (reference) the fuzzy planner evaluating every point without its shortcuts; near:
// the scan with every point near (bench_scan.hpp).
void bm_step(benchmark::State& bench, PlannerKind kind, bool reference = false, bool near = false) {
  const PlannerConfig config = load_planner_config(kConfig);
  const auto planner = bench::make_bench_planner(config, kind, reference);  // mode paper
  bench::BenchScenario scenario(*planner, static_cast<std::size_t>(bench.range(0)), near,
                                config.limits);
  for (auto _ : bench) {
    PlannerOutput out = scenario.step();
    benchmark::DoNotOptimize(out);
  }
  bench.SetItemsProcessed(bench.iterations() * bench.range(0));
}

void bm_fuzzy(benchmark::State& s) {
  bm_step(s, PlannerKind::kFuzzy);
}
void bm_fuzzy_reference(benchmark::State& s) {
  bm_step(s, PlannerKind::kFuzzy, true);
}
void bm_fuzzy_near(benchmark::State& s) {
  bm_step(s, PlannerKind::kFuzzy, false, true);
}
void bm_apf(benchmark::State& s) {
  bm_step(s, PlannerKind::kApf);
}
void bm_vfh(benchmark::State& s) {
  bm_step(s, PlannerKind::kVfh);
}
// mode navigator: memory update, memory points, search (bounded per step), subgoal; the robot
// drives 5 cm per step so the memory rolls.
void bm_navigator(benchmark::State& bench) {
  const PlannerConfig config = load_planner_config(kConfig);
  const auto planner =
      bench::make_bench_planner(config, PlannerKind::kFuzzy, false, TrapMode::kNavigator);
  bench::BenchScenario scenario(*planner, static_cast<std::size_t>(bench.range(0)), false,
                                config.limits, true);
  for (auto _ : bench) {
    PlannerOutput out = scenario.step();
    benchmark::DoNotOptimize(out);
  }
  bench.SetItemsProcessed(bench.iterations() * bench.range(0));
}

// One evaluation of each rule base of the fuzzy planner (a step runs levels 1 and 2 once per
// obstacle point, goal layer 1 for the points near the way, goal layer 2 once).
void bm_rule_base(benchmark::State& bench, int which) {
  PlannerConfig config = load_planner_config(kConfig);
  const FuzzyPlanner planner(config);
  const fuzzy::CompiledEngine* engines[] = {&planner.level1(), &planner.level2(),
                                            &planner.goal_level1(), &planner.goal_level2()};
  const fuzzy::CompiledEngine& e = *engines[which];
  fuzzy::Workspace ws = e.make_workspace();
  std::vector<double> out(e.output_count());
  double in[2] = {0.0, 0.0};
  std::uint64_t k = 0;
  for (auto _ : bench) {
    // Sweep the input space so every rule fires now and then.
    ++k;
    for (std::size_t i = 0; i < 2; ++i) {
      const double t = static_cast<double>((k * (i == 0 ? 7919U : 104729U)) % 1000U) / 1000.0;
      in[i] = e.input_min(i) + t * (e.input_max(i) - e.input_min(i));
    }
    e.process(in, out, ws);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK_CAPTURE(bm_rule_base, level1, 0)->Name("rulebase/obstacle_level1");
BENCHMARK_CAPTURE(bm_rule_base, level2, 1)->Name("rulebase/obstacle_level2");
BENCHMARK_CAPTURE(bm_rule_base, goal1, 2)->Name("rulebase/goal_level1");
BENCHMARK_CAPTURE(bm_rule_base, goal2, 3)->Name("rulebase/goal_level2");

BENCHMARK(bm_fuzzy)->Name("fuzzy")->Arg(16)->Arg(64)->Arg(180);
BENCHMARK(bm_fuzzy_reference)->Name("fuzzy_every_point")->Arg(16)->Arg(64)->Arg(180);
BENCHMARK(bm_fuzzy_near)->Name("fuzzy_near")->Arg(16)->Arg(64)->Arg(180);
BENCHMARK(bm_apf)->Name("apf")->Arg(16)->Arg(64)->Arg(180);
BENCHMARK(bm_vfh)->Name("vfh")->Arg(16)->Arg(64)->Arg(180);
BENCHMARK(bm_navigator)->Name("fuzzy_navigator")->Arg(16)->Arg(72)->Arg(180);

// Collects per-run times for the summary table: the median over --benchmark_repetitions
// (a shared machine slows single runs down at random).
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();  // e.g. "fuzzy/16"
      const auto slash = name.find('/');
      if (slash == std::string::npos || r.run_type != Run::RT_Iteration) continue;
      if (name.starts_with("rulebase/") || name.starts_with("fuzzy_navigator/")) continue;
      const int readings = std::stoi(name.substr(slash + 1));
      // CPU time: the machine is shared, wall time would include other processes' slices.
      runs_us_[readings][name.substr(0, slash)].push_back(
          r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e6);
    }
  }
  void print_table() const {
    std::printf(
        "\n| readings | fuzzy [us/step] | APF [us/step] | VFH+ [us/step] | fuzzy [ns/reading] | "
        "fuzzy, every point evaluated [us/step] | fuzzy, every point near [us/step] |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& [readings, runs] : runs_us_) {
      const auto& by_planner = runs;  // clang (C++20) cannot capture a structured binding
      auto get = [&](const char* k) {
        const auto it = by_planner.find(k);
        if (it == by_planner.end()) return std::nan("");
        std::vector<double> v = it->second;
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        return v[v.size() / 2];
      };
      std::printf("| %d | %.2f | %.2f | %.2f | %.0f | %.2f | %.2f |\n", readings, get("fuzzy"),
                  get("apf"), get("vfh"), 1e3 * get("fuzzy") / readings, get("fuzzy_every_point"),
                  get("fuzzy_near"));
    }
  }

 private:
  std::map<int, std::map<std::string, std::vector<double>>> runs_us_;
};

// Step cost of mode navigator: a step's cost varies (a search begins every replan period,
// expansions are bounded per step, the memory rolls), so the figures are percentiles of
// single steps, not a mean: the step's own CPU time (CLOCK_THREAD_CPUTIME_ID: what the step
// costs, whatever else runs on the machine) and its wall time (steady_clock: that plus
// preemption, which on a shared machine dominates the tail).
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void print_navigator_percentiles(int steps) {
  const PlannerConfig config = load_planner_config(kConfig);
  const auto planner =
      bench::make_bench_planner(config, PlannerKind::kFuzzy, false, TrapMode::kNavigator);
  std::printf(
      "\n| readings | navigator CPU p50 [us] | CPU p99 [us] | CPU p99.9 [us] | CPU max [us] | "
      "wall p50 [us] | wall p99 [us] | steps |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::size_t readings : {16U, 72U, 180U}) {
    bench::BenchScenario scenario(*planner, readings, false, config.limits, true);
    for (int i = 0; i < 500; ++i) (void)scenario.step();  // warm-up
    std::vector<double> cpu(static_cast<std::size_t>(steps));
    std::vector<double> wall(static_cast<std::size_t>(steps));
    for (std::size_t i = 0; i < cpu.size(); ++i) {
      const double c0 = thread_cpu_us();
      const auto w0 = std::chrono::steady_clock::now();
      PlannerOutput out = scenario.step();
      const auto w1 = std::chrono::steady_clock::now();
      cpu[i] = thread_cpu_us() - c0;
      benchmark::DoNotOptimize(out);
      wall[i] = std::chrono::duration<double, std::micro>(w1 - w0).count();
    }
    std::sort(cpu.begin(), cpu.end());
    std::sort(wall.begin(), wall.end());
    const auto at = [](const std::vector<double>& v, double q) {
      return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
    };
    std::printf("| %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d |\n", readings, at(cpu, 0.5),
                at(cpu, 0.99), at(cpu, 0.999), cpu.back(), at(wall, 0.5), at(wall, 0.99), steps);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_table();
  print_navigator_percentiles(20000);
  benchmark::Shutdown();
  return 0;
}
