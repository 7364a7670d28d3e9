#pragma once
// The step() shared by the three planners: input checks and safe stops, perception, the
// planner-specific decision (plan()), trap detection and escape (mode: escape), and the
// command mapping. Subclasses only decide where to go.
#include "core/planner/command_mapping.hpp"
#include "core/planner/perception.hpp"
#include "core/planner/planner.hpp"
#include "core/planner/planner_config.hpp"

namespace fuzzynav::core {

struct PlanResult {
  MotionRequest request;
  PlannerMode mode = PlannerMode::kGoalSeeking;
  bool fired = true;  // false: the rule bases produced nothing (fuzzy only)
};

class LocalPlanner : public Planner {
 public:
  explicit LocalPlanner(const PlannerConfig& config) : config_(config) {}

  PlannerOutput step(const PlannerInput& input, PlannerState& state,
                     std::int64_t now_ns) const noexcept final;

  const PlannerConfig& config() const noexcept { return config_; }

 protected:
  // Decides the motion and fills the diagnostics it owns (point_danger, goal_danger,
  // goal_attention, max_danger). Real-time safe.
  virtual PlanResult plan(const Perception& perception, const PlannerInput& input,
                          PlannerState& state, Diagnostics& diag) const noexcept = 0;

 private:
  // The escape's motion (trap.behaviour); may turn perception's goal (side_goal).
  MotionRequest escape_request(Perception& perception, const PlannerInput& input,
                               PlannerState& state) const noexcept;

  PlannerConfig config_;
};

}  // namespace fuzzynav::core
