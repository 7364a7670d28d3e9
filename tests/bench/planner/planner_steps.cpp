// fuzzynav-planner-steps: runs a fixed number of planner steps on the benchmark's scans and
// prints a checksum of every output bit that matters, for noise-free instruction counts
// (the shared machine makes wall times noisy) and old-vs-new comparisons:
//   valgrind --tool=callgrind --collect-atstart=no
//     --toggle-collect='fuzzynav::core::LocalPlanner::step*'
//     fuzzynav-planner-steps --planner fuzzy --readings 16 --steps 1000
//   instructions per step = callgrind's total / steps.
#include <CLI/CLI.hpp>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "core/planner/fuzzy_planner.hpp"
#include "core/planner/planner_factory.hpp"
#include "tests/bench/planner/bench_scan.hpp"

int main(int argc, char** argv) {
  using namespace fuzzynav::core;
  CLI::App app{"fixed number of planner steps on the benchmark scans, with an output checksum"};
  std::string planner_name = "fuzzy";
  std::size_t readings = 16;
  std::int64_t steps = 1000;
  std::string config_path = std::string(FUZZYNAV_SOURCE_DIR) + "/config/planner.yaml";
  app.add_option("--planner", planner_name, "fuzzy | fuzzy_every_point | apf | vfh")
      ->check(CLI::IsMember({"fuzzy", "fuzzy_every_point", "apf", "vfh"}));
  app.add_option("--readings", readings, "readings per scan")->check(CLI::Range(1, 256));
  app.add_option("--steps", steps, "steps to run")->check(CLI::PositiveNumber);
  app.add_option("--config", config_path, "planner YAML");
  std::string mode = "paper";
  app.add_option("--mode", mode, "paper | escape | navigator")
      ->check(CLI::IsMember({"paper", "escape", "navigator"}));
  bool near = false;
  app.add_flag("--near", near, "every point near (no flat region: the fuzzy worst case)");
  CLI11_PARSE(app, argc, argv);

  const PlannerConfig config = load_planner_config(config_path);
  const bool every_point = planner_name == "fuzzy_every_point";
  const PlannerKind kind = planner_name == "apf"   ? PlannerKind::kApf
                           : planner_name == "vfh" ? PlannerKind::kVfh
                                                   : PlannerKind::kFuzzy;
  const TrapMode trap_mode = mode == "paper"    ? TrapMode::kPaper
                             : mode == "escape" ? TrapMode::kEscape
                                                : TrapMode::kNavigator;
  const auto planner = bench::make_bench_planner(config, kind, every_point, trap_mode);
  bench::BenchScenario scenario(*planner, readings, near, config.limits,
                                trap_mode == TrapMode::kNavigator);
  std::uint64_t sum = 0;  // FNV-1a over the outputs' bits
  auto mix = [&sum](std::uint64_t v) { sum = (sum ^ v) * 1099511628211ULL; };
  for (std::int64_t k = 1; k <= steps; ++k) {
    const PlannerOutput out = scenario.step();
    mix(std::bit_cast<std::uint64_t>(out.command.linear_mps));
    mix(std::bit_cast<std::uint64_t>(out.command.angular_radps));
    mix(std::bit_cast<std::uint64_t>(out.command.steering));
    mix(static_cast<std::uint64_t>(out.status));
    mix(std::bit_cast<std::uint64_t>(out.diag.max_danger));
    mix(std::bit_cast<std::uint64_t>(out.diag.goal_danger));
    mix(std::bit_cast<std::uint64_t>(out.diag.goal_attention));
    for (std::size_t i = 0; i < readings; ++i) {
      mix(std::bit_cast<std::uint32_t>(out.diag.point_danger[i]));
    }
  }
  std::printf("planner %s%s readings %zu steps %lld checksum %016llx\n", planner_name.c_str(),
              near ? " near" : "", readings, static_cast<long long>(steps),
              static_cast<unsigned long long>(sum));
  return 0;
}
