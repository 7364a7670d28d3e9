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
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "core/fuzzy/compiled_engine.hpp"
#include "core/planner/local_planner.hpp"

namespace fl {
class Engine;
}

namespace fuzzynav::core {

class FuzzyPlanner final : public LocalPlanner {
 public:
  struct Options {
    // Reuse a rule base's result for inputs that give every one of its input terms the same
    // membership as an earlier evaluation (see FlatRegions), across readings within a step
    // and per reading across steps (State::evaluations: a fixed sensor repeats its bearing,
    // a far point stays in "very_far", a stopped robot repeats its scan): same output to the
    // last bit, fewer evaluations. false: every point is evaluated (the reference for tests).
    bool reuse_results = true;
  };

  // Intervals of one input over which every term of that input has a constant membership
  // (0 or a plateau), derived from the rule base's terms at load time: all values in one
  // interval give the rule base the same output (e.g. every clearance beyond the last
  // vertex of "far", every bearing behind the last vertex of "quite_left").
  struct FlatRegions {
    static constexpr std::size_t kMax = 32;
    std::array<double, kMax> lo{};
    std::array<double, kMax> hi{};
    std::size_t count = 0;
    // Index of the interval holding x, or -1 (also for NaN).
    int find(double x) const noexcept;
  };

  // The goal layer-1 inputs (0: offset, 1: position) that can bar the way: the bounding box
  // of the antecedent terms' supports of every rule concluding another term than the rules
  // that fire with nothing barring the way (offset at its maximum, half-way to the goal).
  // Open intervals, infinite where a term reaches its range's end. Points outside give the
  // floor value and are not evaluated.
  struct BarrierBox {
    double lo[2] = {0.0, 0.0};
    double hi[2] = {0.0, 0.0};
  };

  // The result of a two-input rule base: valid for inputs whose flat-region index (>= 0)
  // equals `region`, or, outside any flat region (-1), that equal `in`; -2 matches nothing.
  // An entry is used only for inputs it matches, so results are bit-identical to evaluating.
  struct Evaluation {
    double in[2] = {0.0, 0.0};
    double out = 0.0;
    std::int8_t region[2] = {-2, -2};
  };

  // The recent results of one single-output rule base, keyed by what decides its output: per
  // input the flat region, or the exact value outside any. A pure function of its inputs, so
  // entries stay valid across steps and readings.
  class ResultMemo {
   public:
    static constexpr std::size_t kEntries = 8;
    const double* find(const int (&region)[2], const double (&x)[2]) const noexcept;
    void add(const Evaluation& e) noexcept;

   private:
    std::array<Evaluation, kEntries> entries_{};
    std::size_t next_ = 0;
    std::size_t used_ = 0;
  };

  // LocalState, the fuzzy engine's scratch and the memory of rule-base results, all of one
  // robot: any number of threads may step one planner, each with its own states.
  struct State final : LocalState {
    // Per reading, the last level 1 and level 2 results (64 bytes per reading, 16 kB).
    std::array<std::array<Evaluation, 2>, kMaxReadings> evaluations{};
    // Level 1 and 2 results shared by the readings (inputs flat in both, e.g. far and behind)
    // and by the navigator's memory points (which have no reading).
    std::array<ResultMemo, 2> shared{};
    // The compiled engines' scratch: level 1, level 2, goal layers 1 and 2.
    std::array<fuzzy::Workspace, 4> workspaces;

   private:
    friend class FuzzyPlanner;
    explicit State(const FuzzyPlanner& maker);
  };

  // Imports each rule file once and compiles it; throws fuzzy::LoadError "FILE:LINE: what".
  explicit FuzzyPlanner(const PlannerConfig& config) : FuzzyPlanner(config, Options{}) {}
  FuzzyPlanner(const PlannerConfig& config, Options options);
  ~FuzzyPlanner() override;

  std::string_view name() const noexcept override { return "fuzzy"; }

  // The rule bases, for tests and tools (e.g. checking each Table 1 / Table 2 rule).
  const fuzzy::CompiledEngine& level1() const noexcept { return level1_.engine; }
  const fuzzy::CompiledEngine& level2() const noexcept { return level2_.engine; }
  const fuzzy::CompiledEngine& goal_level1() const noexcept { return goal1_.engine; }
  const fuzzy::CompiledEngine& goal_level2() const noexcept { return goal2_.engine; }
  // Flat regions of input `input` (0 or 1, the order of the names the planner reads) of
  // level 1 (which = 0) or level 2 (which = 1).
  const FlatRegions& flat_regions(int which, int input) const noexcept {
    return (which == 0 ? level1_ : level2_).flat[input];
  }
  const BarrierBox& barrier_box() const noexcept { return barrier_; }

 protected:
  std::unique_ptr<LocalState> make_local_state() const override;
  void reset_local(LocalState& state) const noexcept override;
  PlanResult plan(const Perception& perception, const PlannerInput& input, LocalState& state,
                  Diagnostics& diag) const noexcept override;

 private:
  // A rule base with its variables resolved by name and its input ranges for clamping.
  struct RuleBase {
    fuzzy::CompiledEngine engine;
    std::size_t in[2] = {0, 0};
    std::size_t out[2] = {0, 0};
    double in_min[2] = {0, 0};
    double in_max[2] = {0, 0};
    FlatRegions flat[2] = {};
    bool pure = false;  // output a function of the inputs alone (no lock-previous)
  };
  // The four rule bases and what is derived from them, each file imported once.
  struct Rules;

  FuzzyPlanner(const PlannerConfig& config, Options options, Rules rules);
  static Rules load_rules(const FuzzyParams& params);
  // Compiles `engine` (imported from `path`) and derives its flat regions.
  static RuleBase load(const std::string& path, const fl::Engine& engine, const std::string& text,
                       const char* in0, const char* in1, const char* out0, const char* out1);

  RuleBase level1_;
  RuleBase level2_;
  RuleBase goal1_;
  RuleBase goal2_;
  Options options_;
  double goal_danger_floor_ = 0.0;  // goal layer 1 with nothing barring the way
  BarrierBox barrier_;
};

}  // namespace fuzzynav::core
