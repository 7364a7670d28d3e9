#pragma once
// The paper's fuzzy planner (Aminaiee): per sensed point, level 1 turns (clearance, bearing)
// into a dangerousness and level 2 turns (dangerousness, bearing) into an avoidance steering;
// the goal unit turns the points that bar the straight way into the goal's dangerousness,
// then (goal dangerousness, goal bearing) into goal steering and attention. All four rule
// bases are FLL files run by the compiled fuzzy engine.
//
// Combination (the paper leaves it open; our choice, measured with fuzzynav-sim on BARN):
//   tau_avoid = sum_i w_i tau_i / sum_i w_i,   w_i = danger_i ^ danger_weight_exponent (4)
//     the most dangerous points decide the way round; a plain mean (exponent 1 or 2) lets
//     points on both sides cancel and leaves the robot undecided in front of a gap
//     (BARN subsets, 2 x 20 worlds, paper mode: exponent 1: 55 %, 2: 55 %, 4: 78 %, 8: 65 %).
//     Opposite walls of a corridor still cancel and centre the robot.
//   D = max_i danger_i,  A = attention
//   tau = (A tau_goal + D tau_avoid) / (A + D)
//     a visible goal (A high) pulls; near a dangerous point (D high) avoidance wins.
//   speed fraction = 1 - danger_speed_gain * D, then the shared braking governor and the
//     turn and goal slow-downs of the command mapping.
#include <atomic>
#include <memory>

#include "core/fuzzy/compiled_engine.hpp"
#include "core/planner/local_planner.hpp"

namespace fuzzynav::core {

class FuzzyPlanner final : public LocalPlanner {
 public:
  // Loads and compiles the four rule bases; throws fuzzy::LoadError naming the file.
  explicit FuzzyPlanner(const PlannerConfig& config);
  ~FuzzyPlanner() override;
  FuzzyPlanner(const FuzzyPlanner&) = delete;
  FuzzyPlanner& operator=(const FuzzyPlanner&) = delete;

  std::string_view name() const noexcept override { return "fuzzy"; }

  // The rule bases, for tests and tools (e.g. checking each Table 1 / Table 2 rule).
  const fuzzy::CompiledEngine& level1() const noexcept { return level1_.engine; }
  const fuzzy::CompiledEngine& level2() const noexcept { return level2_.engine; }
  const fuzzy::CompiledEngine& goal_level1() const noexcept { return goal1_.engine; }
  const fuzzy::CompiledEngine& goal_level2() const noexcept { return goal2_.engine; }

 protected:
  PlanResult plan(const Perception& perception, const PlannerInput& input, PlannerState& state,
                  Diagnostics& diag) const noexcept override;

 private:
  // A rule base with its variables resolved by name and its input ranges for clamping.
  struct RuleBase {
    fuzzy::CompiledEngine engine;
    std::size_t in[2] = {0, 0};
    std::size_t out[2] = {0, 0};
    double in_min[2] = {0, 0};
    double in_max[2] = {0, 0};
  };
  // Scratch for one step; a small pool lets several threads step one planner (parallel
  // simulator episodes) without locks: a slot is claimed with one atomic test-and-set.
  struct Slot;

  static RuleBase load(const std::string& path, const char* in0, const char* in1, const char* out0,
                       const char* out1);

  RuleBase level1_;
  RuleBase level2_;
  RuleBase goal1_;
  RuleBase goal2_;
  double goal_danger_floor_ = 0.0;  // goal layer 1 with nothing barring the way
  std::unique_ptr<Slot[]> slots_;
};

}  // namespace fuzzynav::core
