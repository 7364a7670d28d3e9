// Per-step time of each planner at 16, 64 and 180 range readings, and a side-by-side table.
// Every reading sees an obstacle (the worst case: no reading is skipped as "nothing seen").
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/planner/fuzzy_planner.hpp"
#include "core/planner/planner_factory.hpp"

namespace {

using namespace fuzzynav::core;

const std::string kConfig = std::string(FUZZYNAV_SOURCE_DIR) + "/config/planner.yaml";

std::vector<RangeReading> cluttered_ring(std::size_t n) {
  std::vector<RangeReading> ring(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double b =
        std::remainder(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n),
                       2.0 * std::numbers::pi);
    ring[i].bearing_rad = b;
    ring[i].mount_x_m = 0.2 * std::cos(b);
    ring[i].mount_y_m = 0.2 * std::sin(b);
    ring[i].range_m = 0.4 + 1.6 * std::abs(std::sin(3.0 * b + 0.3));
    ring[i].min_range_m = 0.02;
    ring[i].max_range_m = 5.0;
    ring[i].valid = true;
  }
  return ring;
}

// kind, or (reference) the fuzzy planner evaluating every point without its shortcuts.
void bm_step(benchmark::State& bench, PlannerKind kind, bool reference = false) {
  PlannerConfig config = load_planner_config(kConfig);
  config.kind = kind;
  std::unique_ptr<const Planner> planner;
  if (reference) {
    planner = std::make_unique<const FuzzyPlanner>(config, FuzzyPlanner::Options{false});
  } else {
    planner = make_planner(config);
  }
  const auto clean = cluttered_ring(static_cast<std::size_t>(bench.range(0)));
  auto ring = clean;
  PlannerInput in;
  in.readings = ring;
  in.goal = Goal{6.0, 2.0, 0.5, true};
  in.limits = config.limits;
  PlannerState state;
  std::int64_t now_ns = 0;
  std::uint64_t noise = 1;
  for (auto _ : bench) {
    now_ns += 100'000'000;
    // Small pose changes keep the trap detector in its normal (progressing) branch.
    in.pose.x_m = 1e-3 * static_cast<double>(now_ns % 1'000'000'000 / 100'000'000);
    // Range noise (up to +-1 cm, cheap LCG) as from a real sensor, so that no planner is
    // timed on a scan it has seen before (the fuzzy planner reuses results for equal inputs).
    for (std::size_t i = 0; i < ring.size(); ++i) {
      noise = noise * 6364136223846793005ULL + 1442695040888963407ULL;
      ring[i].range_m =
          clean[i].range_m + 0.01 * (static_cast<double>(noise >> 11) * 0x1p-53 - 0.5) * 2.0;
    }
    PlannerOutput out = planner->step(in, state, now_ns);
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
void bm_apf(benchmark::State& s) {
  bm_step(s, PlannerKind::kApf);
}
void bm_vfh(benchmark::State& s) {
  bm_step(s, PlannerKind::kVfh);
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
BENCHMARK(bm_apf)->Name("apf")->Arg(16)->Arg(64)->Arg(180);
BENCHMARK(bm_vfh)->Name("vfh")->Arg(16)->Arg(64)->Arg(180);

// Collects per-run times for the summary table.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();  // e.g. "fuzzy/16"
      const auto slash = name.find('/');
      if (slash == std::string::npos || r.run_type != Run::RT_Iteration) continue;
      if (name.starts_with("rulebase/")) continue;
      const int readings = std::stoi(name.substr(slash + 1));
      // CPU time: the machine is shared, wall time would include other processes' slices.
      times_us_[readings][name.substr(0, slash)] =
          r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e6;
    }
  }
  void print_table() const {
    std::printf(
        "\n| readings | fuzzy [us/step] | APF [us/step] | VFH+ [us/step] | fuzzy [ns/reading] | "
        "fuzzy, every point evaluated [us/step] |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& [readings, by_planner] : times_us_) {
      auto get = [&](const char* k) {
        const auto it = by_planner.find(k);
        return it == by_planner.end() ? std::nan("") : it->second;
      };
      std::printf("| %d | %.2f | %.2f | %.2f | %.0f | %.2f |\n", readings, get("fuzzy"), get("apf"),
                  get("vfh"), 1e3 * get("fuzzy") / readings, get("fuzzy_every_point"));
    }
  }

 private:
  std::map<int, std::map<std::string, double>> times_us_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_table();
  benchmark::Shutdown();
  return 0;
}
